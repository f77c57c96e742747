"""Ctrl-C held off while something that must not be cut is written."""
import contextlib
import signal
import threading


@contextlib.contextmanager
def sigint_held():
    """SIGINT is ignored inside the block (in the main thread, the only one Python delivers signals to). A trainer
    that saw the simulator go is already saving when roslaunch's SIGINT to every node arrives: that second stop
    must not cut the checkpoint or the curves."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
