"""The Python half's layout, checked on its import graph (imports inside functions included): each layer imports
only the layers below it, no module imports a node module, there is no import cycle, only the modules that talk
to ROS load rospy, and no module grows past about 400 lines."""
import ast
import os
import subprocess
import sys

import pytest

SRC = os.path.join(os.path.dirname(__file__), "..", "..", "src")
PACKAGE = os.path.join(SRC, "drl_nav")
SCRIPTS = os.path.join(os.path.dirname(__file__), "..", "..", "scripts")
# Lower ranks first; a module may import its own layer's modules and those of lower ranks. rl and planning share a
# rank: neither imports the other (NavEnv takes a guide object; the planner knows nothing of rewards).
LAYERS = {"common": 0, "agents": 1, "rl": 2, "planning": 2, "analysis": 3, "ros": 4, "nodes": 5, "experiments": 6,
          "tools": 7}
# The layers whose modules talk to ROS, and so may load rospy.
ROS_LAYERS = {"ros", "nodes", "tools"}
MAX_LINES = 400


def modules():
    out = {}
    for folder, _, names in os.walk(PACKAGE):
        for name in names:
            if name.endswith(".py"):
                path = os.path.join(folder, name)
                dotted = os.path.relpath(path, SRC)[:-3].replace(os.sep, ".")
                out[dotted[:-len(".__init__")] if dotted.endswith(".__init__") else dotted] = path
    return out


MODULES = modules()


def imports(path):
    """Every module name an import in the file names, wherever the import stands."""
    names = set()
    for node in ast.walk(ast.parse(open(path).read(), path)):
        if isinstance(node, ast.Import):
            names.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
            names.update("%s.%s" % (node.module, a.name) for a in node.names)
    return names


def graph():
    """module -> the package's modules it imports (a name imported from a module is that module)."""
    return {m: {n for n in imports(p) if n in MODULES and n != m and n != "drl_nav"} for m, p in MODULES.items()}


GRAPH = graph()


def layer(module):
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else None


def test_every_module_is_in_a_layer():
    assert {layer(m) for m in MODULES} - {None} == set(LAYERS)


def test_each_layer_imports_only_the_layers_below_it():
    wrong = ["%s imports %s" % (m, n) for m, deps in GRAPH.items() for n in deps
             if layer(m) and layer(n) != layer(m) and LAYERS[layer(n)] >= LAYERS[layer(m)]]
    assert not wrong


def test_no_module_imports_a_node_module():
    assert not ["%s imports %s" % (m, n) for m, deps in GRAPH.items() for n in deps
                if layer(n) == "nodes" and n != "drl_nav.nodes"]


def test_the_scripts_start_a_node_only_through_its_main():
    """A script takes main from a node module, or names the module to drl_nav.nodes.entry.run, which imports
    it inside its Ctrl-C guard: each module named has a main()."""
    for name in os.listdir(SCRIPTS):
        tree = ast.parse(open(os.path.join(SCRIPTS, name)).read())
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.module == "drl_nav.nodes":
                assert [a.name for a in node.names] == ["entry"], name
            elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith("drl_nav.nodes."):
                assert [a.name for a in node.names] == ["main"], name
            elif (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and node.func.attr == "run"
                  and getattr(node.func.value, "id", "") == "entry"):
                module = "drl_nav.nodes." + node.args[0].value
                assert module in GRAPH, (name, module)
                assert any(isinstance(d, ast.FunctionDef) and d.name == "main"
                           for d in ast.parse(open(MODULES[module]).read()).body), (name, module)


def test_there_is_no_import_cycle():
    state, cycles = {}, []

    def visit(m, stack):
        state[m] = "open"
        for n in sorted(GRAPH[m]):
            if state.get(n) == "open":
                cycles.append(stack[stack.index(n):] + [n])
            elif n not in state:
                visit(n, stack + [n])
        state[m] = "done"

    for m in sorted(GRAPH):
        if m not in state:
            visit(m, [m])
    assert not cycles


def closure(module):
    seen, todo = set(), [module]
    while todo:
        for n in GRAPH[todo.pop()]:
            if n not in seen:
                seen.add(n)
                todo.append(n)
    return seen | {module}


def test_only_the_modules_that_talk_to_ros_import_rospy():
    direct = {m for m, p in MODULES.items() if any(n == "rospy" or n.startswith("rospy.") for n in imports(p))}
    assert direct and all(layer(m) in ROS_LAYERS for m in direct), sorted(direct)
    loaded = {m for m in MODULES if layer(m) and layer(m) not in ROS_LAYERS and closure(m) & direct}
    assert not loaded


def test_the_grid_and_its_report_run_without_loading_rospy():
    """Read from the interpreter itself: rosbag and the message packages load rospy too, which the graph above
    does not see."""
    code = ("import sys; import drl_nav.experiments.cli, drl_nav.analysis.report, drl_nav.rl.training, "
            "drl_nav.planning.guide, drl_nav.ros.launch; print('rospy' in sys.modules, 'drl_nav.common.episodes' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.split() == ["False", "True"], out


@pytest.mark.parametrize("module", sorted(MODULES))
def test_no_module_is_too_long(module):
    with open(MODULES[module]) as f:
        assert sum(1 for _ in f) <= MAX_LINES
