"""What every agent shares: the interface, seeding, and checkpoints.

A checkpoint is one file holding only tensors, written atomically, so it loads
with torch.load(..., weights_only=True). Debian's torch 1.13 refuses plain
floats there (Adam keeps its learning rate as one), so everything that is not
a tensor (hyperparameters, optimiser groups, RNG states) travels as JSON
inside a uint8 tensor.
"""
import json
import os

import numpy as np
import torch

from drl_nav.common.files import atomic_path


class CheckpointError(RuntimeError):
    """A checkpoint that cannot be used: missing, corrupt, or of another agent."""


class Agent:
    name = ""

    def __init__(self, obs_dim, act_dim, hidden=(256, 256), gamma=0.99, tau=0.005, lr=3e-4, seed=0):
        self.obs_dim, self.act_dim = int(obs_dim), int(act_dim)
        self.hidden = tuple(int(h) for h in hidden)
        self.gamma, self.tau, self.lr = float(gamma), float(tau), float(lr)
        self.seed = int(seed)
        torch.manual_seed(self.seed)
        self.rng = np.random.default_rng(self.seed)
        self.updates = 0
        self.modules, self.optimizers = {}, {}
        self.device = torch.device("cpu")

    def to(self, device):
        """Puts the networks on a torch device ("cpu", "cuda", "cuda:1"); the optimisers follow them (torch moves
        parameters in place), and so do the batches sample() gives. Checkpoints are written from CPU copies, so
        that a run trained on a GPU resumes or is evaluated on a machine without one."""
        self.device = torch.device(device)
        for module in self.modules.values():
            module.to(self.device)
        return self

    def tensor(self, obs):
        """One observation as the networks take it: a batch of one, on their device."""
        return to_tensor(obs).to(self.device)

    # The interface -----------------------------------------------------------------
    def act(self, obs, deterministic=False):
        """An action in [-1, 1]^act_dim for one observation."""
        raise NotImplementedError

    def update(self, batch):
        """One gradient step on a batch from sample(); returns scalars to log."""
        raise NotImplementedError

    def reset(self):
        """A new episode begins: an agent with memory forgets the last one; a memoryless one has nothing to."""

    def sample(self, buffer, batch, rng):
        """The batch update() takes: transitions for a memoryless agent (sequences for one with memory)."""
        return self.on_device(buffer.sample(batch, rng))

    def on_device(self, batch):
        return batch if self.device.type == "cpu" else {k: v.to(self.device) for k, v in batch.items()}

    def hyperparameters(self):
        return {"obs_dim": self.obs_dim, "act_dim": self.act_dim, "hidden": list(self.hidden), "gamma": self.gamma,
                "tau": self.tau, "lr": self.lr, "seed": self.seed}

    # Checkpoints -------------------------------------------------------------------
    def save(self, path, extra=None):
        tensors = {}
        for name, module in self.modules.items():
            for key, value in module.state_dict().items():
                tensors["module/%s/%s" % (name, key)] = value.detach().cpu()
        groups = {}
        for name, opt in self.optimizers.items():
            sd = opt.state_dict()
            for idx, state in sd["state"].items():
                for key, value in state.items():
                    tensors["optim/%s/%d/%s" % (name, idx, key)] = torch.as_tensor(value).cpu()
            groups[name] = sd["param_groups"]
        tensors["rng/torch"] = torch.get_rng_state()
        meta = {"algorithm": self.name, "hyperparameters": self.hyperparameters(), "updates": self.updates,
                "optimizer_groups": groups, "numpy_rng": self.rng.bit_generator.state, "extra": extra or {}}
        tensors["meta"] = torch.tensor(list(json.dumps(meta).encode()), dtype=torch.uint8)
        with atomic_path(path) as tmp:
            torch.save(tensors, tmp)

    def load(self, path):
        tensors, meta = read_checkpoint(path)
        if meta["algorithm"] != self.name:
            raise CheckpointError("%s: a %s checkpoint, not %s" % (path, meta["algorithm"], self.name))
        hp = meta["hyperparameters"]
        for field in ("obs_dim", "act_dim", "hidden"):
            mine = list(self.hyperparameters()[field]) if field == "hidden" else self.hyperparameters()[field]
            if hp[field] != mine:
                raise CheckpointError("%s: %s is %s in the checkpoint but %s here" % (path, field, hp[field], mine))
        try:
            for name, module in self.modules.items():
                prefix = "module/%s/" % name
                module.load_state_dict({k[len(prefix):]: v for k, v in tensors.items() if k.startswith(prefix)})
            for name, opt in self.optimizers.items():
                prefix = "optim/%s/" % name
                state = {}
                for k, v in tensors.items():
                    if k.startswith(prefix):
                        idx, key = k[len(prefix):].split("/", 1)
                        state.setdefault(int(idx), {})[key] = v
                opt.load_state_dict({"state": state, "param_groups": meta["optimizer_groups"][name]})
        except (RuntimeError, KeyError, ValueError) as e:
            raise CheckpointError("%s: does not fit this %s agent: %s" % (path, self.name, e)) from e
        torch.set_rng_state(tensors["rng/torch"])
        self.rng.bit_generator.state = meta["numpy_rng"]
        self.updates = meta["updates"]
        return meta["extra"]


def read_checkpoint(path):
    if not os.path.exists(path):
        raise CheckpointError("%s: no such checkpoint" % path)
    try:
        tensors = torch.load(path, map_location="cpu", weights_only=True)
        meta = json.loads(bytes(tensors["meta"].tolist()).decode())
    except Exception as e:  # torch raises several kinds for truncated or foreign files
        raise CheckpointError("%s: not a readable drl_nav checkpoint (%s)" % (path, load_failure(e))) from e
    return tensors, meta


def load_failure(error):
    """Why torch.load refused a file, in words fit for a user: an empty file's EOFError has no message, and
    torch's advice to load with weights_only=False is advice to run whatever a foreign file holds."""
    text = str(error)
    if "WeightsUnpickler error:" in text:
        return "it holds more than tensors (%s), and is not run" % text.split("WeightsUnpickler error:")[-1].strip()
    return text or "%s: the file is empty or cut short" % type(error).__name__


def torch_device(name):
    """The learner's device from its name (cpu, cuda, cuda:N); a ValueError naming it where torch here has no such
    device, so that a run asked for a GPU does not train on the CPU unawares."""
    try:
        device = torch.device(name)
    except RuntimeError:
        raise ValueError("device %r: not a torch device (cpu, cuda, cuda:N)" % name) from None
    if device.type not in ("cpu", "cuda"):
        raise ValueError("device %r: the learner runs on cpu or cuda" % name)
    if device.type == "cuda" and (not torch.cuda.is_available() or (device.index or 0) >= torch.cuda.device_count()):
        raise ValueError("device %r: torch %s here sees %d CUDA device(s)" % (name, torch.__version__,
                                                                           torch.cuda.device_count()))
    return device


def to_tensor(obs):
    return torch.as_tensor(np.asarray(obs, dtype=np.float32)).unsqueeze(0)
