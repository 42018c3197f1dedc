# The formula as printed in §V-B (with the one-behaviour conjunct added by rtlplan).
# `rtlplan check` finds its deadlocks; see mannequin.yaml for the fix.
task: mannequin as printed
uncontrollable: {wet: '', leg: '', hand: '', back: '', human: ''}
controllable: {wleg: {motion: a}, whand: {motion: b}, wback: {motion: c}, dp: {reach: d}, bp: {reach: e}}
formula: G((wet & leg & !back) -> wleg) & G((wet & hand & !back) -> whand) & G((wet & back) -> wback) & G(!wet -> dp) & G((human & wet) -> bp) & G((!human & wet) -> true)
