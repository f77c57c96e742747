"""The evaluation's bag, owned by the evaluator: `rosbag record` into a folder of its own beside the target, and
the finished bag linked into place only once the recording has closed. A bag already at the target is never
replaced (os.link refuses), and a recording that ends early is kept beside it as <name>.incomplete.bag, so that
neither a Ctrl-C nor a crash leaves a bag of part of the episodes under the name of a whole one."""
import os
import shutil
import subprocess
import tempfile

from drl_nav.ros import launch as rosenv


class BagExists(RuntimeError):
    pass


class BagRecorder:
    def __init__(self, target, topics, node_name="recorder"):
        self.target = os.path.abspath(target)
        if os.path.exists(self.target):
            raise BagExists("bag:=%s exists: an evaluation never replaces a bag; remove it or name another"
                            % self.target)
        folder = os.path.dirname(self.target)
        os.makedirs(folder, exist_ok=True)
        self.tmpdir = tempfile.mkdtemp(prefix=".recording_", dir=folder)
        self.recording = os.path.join(self.tmpdir, os.path.basename(self.target))
        self.log = open(os.path.join(self.tmpdir, "record.log"), "w")
        # rosrun execs the C++ recorder (as the launches did): the `rosbag record` wrapper would exit on SIGINT
        # before its child has closed the bag.
        self.proc = subprocess.Popen(["rosrun", "rosbag", "record", "__name:=" + node_name, "-O", self.recording]
                                     + list(topics),
                                     stdout=self.log, stderr=subprocess.STDOUT, start_new_session=True)
        self.node = "/" + node_name

    def finish(self, complete):
        """Stops the recorder, waits for it to close the bag, and puts the bag in place: at the target when
        complete, else beside it as <name>.incomplete.bag. Returns where it went (None: no bag was written)."""
        rosenv.stop(self.proc, grace=30)
        self.log.close()
        stem = os.path.splitext(self.target)[0]
        place = self.target if complete else stem + ".incomplete.bag"
        try:
            if not os.path.exists(self.recording):
                if not complete:
                    return None
                with open(self.log.name) as f:
                    raise RuntimeError("rosbag record wrote no %s (exit %s): %s" % (
                        self.recording, self.proc.returncode, f.read()[-2000:]))
            if os.path.exists(place) and not complete:
                os.remove(place)  # the last incomplete attempt's
            os.link(self.recording, place)  # no-replace: FileExistsError if a bag came there meanwhile
            return place
        finally:
            shutil.rmtree(self.tmpdir, ignore_errors=True)
