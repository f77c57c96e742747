"""matplotlib's pyplot on the headless Agg backend, the one place that chooses it (before pyplot is imported,
as matplotlib requires), imported only when a figure is drawn: the nodes and the grid that draw none skip it."""


def pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt
