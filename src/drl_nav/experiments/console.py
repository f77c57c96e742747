"""The grid's log lines."""
import time


def duration(seconds):
    return "%d h %02d min" % divmod(int(round(seconds / 60)), 60) if seconds >= 3600 else "%d min" % round(seconds / 60)


def log(msg):
    print("[experiments %s] %s" % (time.strftime("%H:%M:%S"), msg), flush=True)
