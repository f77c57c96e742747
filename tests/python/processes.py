"""The tests' view of a process tree, from /proc."""
import os


def descendants(root):
    """root and every process below it (roslaunch puts its nodes in sessions of their own)."""
    parent = {}
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            with open("/proc/%s/stat" % pid) as f:
                parent[int(pid)] = int(f.read().rsplit(")", 1)[1].split()[1])  # field 4 of stat, the parent
        except (OSError, IndexError, ValueError):
            continue
    out, todo = [], [root]
    while todo:
        pid = todo.pop()
        out.append(pid)
        todo += [child for child, p in parent.items() if p == pid]
    return out
