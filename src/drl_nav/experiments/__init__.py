"""The thesis's experiment grid (chapter 4): every algorithm x reward x seed
trained with the same step budget, each policy validated and evaluated on
the 64 fixed episodes of the unseen worlds, and docs/results.md written
(drl_nav.analysis.report) from what that left on disk.

A run lives in <runs>/<algorithm>_<reward>_s<seed>/: the trainer's run
directory (resumed where a checkpoint exists, so a grid may span sessions),
plus eval_<world>.json, evaluate_bag's summary of the run's bag. `publish`
copies the small files a reader needs into results/grids/<grid>/, which is what the
report reads and what the repository keeps.
"""
