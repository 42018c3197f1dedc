# The formula as printed in §V-A (with the one-behaviour conjunct added by rtlplan).
# `rtlplan check` finds the deadlock of left & right; see whiteboard.yaml for the fix.
task: whiteboard as printed
uncontrollable: {eraser: '', left: '', right: '', stain: ''}
controllable: {wleft: {motion: a}, wright: {motion: b}, wstain: {motion: c}, sp: {reach: d}, ep: {reach: e}}
formula: G((eraser & left & !stain) -> wleft) & G((eraser & right & !stain) -> wright) & ((eraser & stain) -> sp) & (!eraser -> ep) & G((eraser & stain) -> (sp U wstain))
