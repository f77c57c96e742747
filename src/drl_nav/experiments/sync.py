"""The head's copy of each run directory, and the copies on the nodes that train or evaluate it: what a node sends
at every checkpoint, how the head takes it in without ever holding a checkpoint whose buffer is missing, and
which attempt may write. Plain file work, no Ray: drl_nav.experiments.cluster puts RunStore in an actor on the
head and calls the rest from its tasks.

Paths are relative to a runs folder: <name>/... for a run directory, <name>.train.log and <name>.evaluate.log
for the logs the grid keeps beside it."""
import json
import os
import shutil
import time

from drl_nav.common import files
from drl_nav.common.rundir import CHECKPOINT

LOGS = (".train.log", ".evaluate.log")
STATE = "cluster.json"  # in the runs folder: where each task runs, and the grid's progress (experiments status)
SNAPSHOT_TRIES = 5


def _temporary(relpath):
    return ".tmp" in os.path.basename(relpath)


def listing(root, name):
    """{relpath: (size, mtime_ns)} of a run's files and logs under root; temporaries of writes in progress left
    out."""
    out = {}
    paths = [os.path.join(root, name + suffix) for suffix in LOGS]
    for folder, _, names in os.walk(os.path.join(root, name)):
        paths += [os.path.join(folder, n) for n in names]
    for path in paths:
        rel = os.path.relpath(path, root)
        if _temporary(rel):
            continue
        try:
            st = os.stat(path)
        except FileNotFoundError:  # a log not written yet; a buffer the trainer removed meanwhile
            continue
        out[rel] = (st.st_size, st.st_mtime_ns)
    return out


def checkpoint_stamp(root, name):
    """What changes when the trainer writes a checkpoint (its rename gives a new inode); None before the first."""
    try:
        st = os.stat(os.path.join(root, name, CHECKPOINT))
        return st.st_ino, st.st_mtime_ns
    except FileNotFoundError:
        return None


def snapshot(root, name, sent):
    """(changed, keep): the contents of the files that changed since `sent` (a listing of what the head has
    from this node), and the run's whole listing now, which is `sent` once the head has it. A checkpoint written
    while the files are read would pair one step's checkpoint with another step's buffer: read again until the
    checkpoint stands still across the read."""
    for _ in range(SNAPSHOT_TRIES):
        before = checkpoint_stamp(root, name)
        keep = listing(root, name)
        changed = {}
        try:
            for rel, stat in keep.items():
                if sent.get(rel) != stat:
                    with open(os.path.join(root, rel), "rb") as f:
                        changed[rel] = f.read()
        except FileNotFoundError:
            continue
        if checkpoint_stamp(root, name) == before:
            return changed, keep
        time.sleep(0.2)
    raise RuntimeError("%s: its checkpoint changed under each of %d reads; not sent" % (
        os.path.join(root, name), SNAPSHOT_TRIES))


def apply(root, name, changed, keep):
    """Writes what a snapshot sent into root: every file atomically, the checkpoint last, since its rename is what
    switches the run to the buffer it names (written before it); then removes what the node no longer has (the
    buffer of the checkpoint before)."""
    order = sorted(changed, key=lambda rel: os.path.basename(rel) == CHECKPOINT)
    for rel in order:
        path = os.path.join(root, rel)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with files.atomic_open(path, "wb") as f:
            f.write(changed[rel])
    for rel in set(listing(root, name)) - set(keep):
        os.remove(os.path.join(root, rel))


def read_all(root, name):
    changed, _ = snapshot(root, name, {})
    return changed


def remove(root, name):
    """A run's copy under root gone, its logs with it."""
    shutil.rmtree(os.path.join(root, name), ignore_errors=True)
    for suffix in LOGS:
        if os.path.exists(os.path.join(root, name + suffix)):
            os.remove(os.path.join(root, name + suffix))


def replace(root, name, contents):
    """Makes root's copy of a run exactly `contents` (what the head holds), before a node starts on it."""
    remove(root, name)
    apply(root, name, contents, list(contents))


class RunStore:
    """The head's side: its runs folder, the attempt that may write each run (a node cut off and then back must
    not overwrite what its retry has written since), and where each task runs, in runs/cluster.json."""

    def __init__(self, root, head=""):
        self.root = root
        self.owner, self.attempts = {}, {}
        self.state = read_state(root)
        self.state.update(tasks={}, head=head)
        self._write()

    def claim(self, name, kind, node_id, node_ip):
        """A task's start on a node: its token for put()."""
        self.attempts[name] = self.attempts.get(name, 0) + 1
        token = "%s#%d" % (name, self.attempts[name])
        self.owner[name] = token
        self.state["tasks"][name] = {"kind": kind, "node_id": node_id, "node_ip": node_ip,
                                     "attempt": self.attempts[name], "since": time.time(), "state": "running"}
        self._write()
        return token

    def get(self, name):
        return read_all(self.root, name)

    def put(self, name, token, changed, keep):
        """False, writing nothing, where a later attempt has claimed the run."""
        if self.owner.get(name) != token:
            return False
        apply(self.root, name, changed, keep)
        self.state["tasks"][name]["synced"] = time.time()
        self._write()
        return True

    def finish(self, name, token, returncode):
        if self.owner.get(name) == token:
            self.state["tasks"][name].update(state="ended", returncode=returncode, ended=time.time())
            self._write()

    def progress(self, line, eta_s):
        self.state["progress"] = {"line": line, "eta_s": eta_s, "at": time.time()}
        self._write()

    def _write(self):
        files.write_json(os.path.join(self.root, STATE), self.state)


def read_state(root):
    """runs/cluster.json: {"head": the head's node id, "tasks": {name: {kind, node_id, node_ip, attempt, since,
    state, ...}}, "progress": {line, eta_s, at}}; no tasks where no grid has run on Ray there."""
    try:
        with open(os.path.join(root, STATE)) as f:
            return json.load(f)
    except (FileNotFoundError, ValueError):
        return {"tasks": {}}
