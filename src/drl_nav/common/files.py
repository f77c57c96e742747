"""The one way this package writes a file a reader may be looking at: to a temporary name beside it, then
renamed over it (rename is atomic on POSIX), so that a reader sees the old file or the new one and never half
of one, and a writer that dies leaves the old file whole."""
import contextlib
import csv
import json
import os
import shutil


@contextlib.contextmanager
def atomic_path(path, suffix=""):
    """Yields a temporary path beside `path` to write to; on success it replaces `path`, on failure it is
    removed. suffix: kept at the end of the temporary name, for writers that choose a format by extension
    (matplotlib's savefig)."""
    tmp = "%s.tmp%s" % (path, suffix)
    try:
        yield tmp
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.remove(tmp)
        raise


@contextlib.contextmanager
def atomic_open(path, mode="w", **kwargs):
    with atomic_path(path) as tmp:
        with open(tmp, mode, **kwargs) as f:
            yield f


def write_text(path, text):
    with atomic_open(path) as f:
        f.write(text)


def write_json(path, data):
    with atomic_open(path) as f:
        json.dump(data, f, indent=1, default=float)


def write_csv(path, fields, rows):
    """rows (dicts) under a header of fields."""
    with atomic_open(path, newline="") as f:
        w = csv.DictWriter(f, fields, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)


def copy(src, dst):
    with atomic_path(dst) as tmp:
        shutil.copyfile(src, tmp)


def read_csv(path):
    """The rows of a CSV file as dicts; [] where there is no file."""
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))
