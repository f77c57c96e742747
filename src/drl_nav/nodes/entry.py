"""How a node's script starts its main(): a Ctrl-C (or roslaunch ending every node because a required one ended)
while the node is still importing torch or waiting for the simulator is a stop, not a crash, and says so in a
line instead of a traceback from deep inside an import."""
import importlib
import os
import signal
import sys


def _stopped():
    sys.stderr.write("%s: stopped before it had begun (Ctrl-C, or roslaunch ending every node because a required "
                     "one ended: its output says which)\n" % os.path.basename(sys.argv[0]))
    return 130


def run(module, *args):
    """Imports drl_nav.nodes.<module> (by name: this module is the scripts' way in, not a library of the nodes)
    and returns its main(*args)'s exit code."""
    # torch turns a KeyboardInterrupt raised inside its import into a RuntimeError: a SIGINT during the import
    # is only noted, and acted on once the import is done.
    signals = []
    previous = signal.signal(signal.SIGINT, lambda *_: signals.append(1))
    try:
        main = importlib.import_module("drl_nav.nodes." + module).main
    finally:
        signal.signal(signal.SIGINT, previous)
    if signals:
        return _stopped()
    try:
        return main(*args)
    except KeyboardInterrupt:
        return _stopped()
