ltl simplify --stats -F examples/specs/whiteboard_authors.ltl -F examples/specs/mannequin_paper.ltl
