ltl print --syntax unicode -F examples/specs/whiteboard_paper.ltl
