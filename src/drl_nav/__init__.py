"""drl_nav: deep reinforcement learning navigation on a simulated Pioneer 3-DX."""
# Before any module of the package imports numpy or torch: their BLAS reads its thread count when it loads.
from drl_nav.common import threads as _threads

_threads.limit()
