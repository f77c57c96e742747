"""How many threads the numerical libraries of a drl_nav process use: one each by default, set by the process
itself, whatever the shell holds.

Debian's OpenBLAS (under numpy and torch) starts a thread per core. Beside a lockstep simulator and a mapper on
two cores, those threads fight both, and a SAC update at 256 x 256 ran 3 times slower with them (issue 36: 10.9
against 32.7 updates/s). The variables are read when the library loads, so drl_nav's package __init__ sets them
before any of its modules imports numpy or torch; a library loaded before that (numpy imported first by a
caller) is told through its own API. DRL_NAV_THREADS=N gives each library N threads instead (a larger machine
with nothing else to run)."""
import ctypes
import os
import sys

VARIABLE = "DRL_NAV_THREADS"
BLAS_VARIABLES = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def wanted(environ=os.environ):
    value = environ.get(VARIABLE, "1")
    if not value.isdigit() or int(value) < 1:
        raise ValueError("%s=%r: expected a whole number of threads >= 1" % (VARIABLE, value))
    return int(value)


def _loaded_openblas():
    """The OpenBLAS libraries this process has loaded (from its memory map)."""
    try:
        with open("/proc/self/maps") as f:
            paths = {line.split()[-1] for line in f if "openblas" in line and ".so" in line}
    except OSError:
        return []
    return sorted(p for p in paths if os.path.isabs(p))


def blas_threads():
    """The thread count of the OpenBLAS this process has loaded, as the library itself reports it; None when
    none is loaded."""
    for path in _loaded_openblas():
        try:
            return int(ctypes.CDLL(path).openblas_get_num_threads())
        except (OSError, AttributeError):
            continue
    return None


def limit(environ=os.environ):
    """Sets the variables (for libraries still to load and for child processes) and the libraries already
    loaded to wanted(); returns it."""
    n = wanted(environ)
    for name in BLAS_VARIABLES:
        environ[name] = str(n)
    for path in _loaded_openblas():
        try:
            ctypes.CDLL(path).openblas_set_num_threads(n)
        except (OSError, AttributeError):
            pass
    if "torch" in sys.modules:
        sys.modules["torch"].set_num_threads(n)
    return n


def described():
    """'OpenBLAS 1, torch 1': what the libraries report, for a node's first log lines."""
    torch = sys.modules.get("torch")
    blas = blas_threads()
    return "OpenBLAS %s, torch %s" % ("not loaded" if blas is None else blas,
                                      "not loaded" if torch is None else torch.get_num_threads())
