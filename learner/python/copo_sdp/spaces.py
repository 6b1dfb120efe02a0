"""The spaces: ``gymnasium.spaces.Box`` when Gymnasium is importable, else a compatible Box.

Gymnasium is not a Debian package, so it is not a dependency. Without it, ``CompatBox`` has the
attributes and methods that Gymnasium and PettingZoo's tests use: shape, dtype, low, high,
sample(), contains(), seed(), the same constructor.
"""
import numpy as np

try:  # the space class every RL library checks with isinstance
    from gymnasium.spaces import Box as _GymnasiumBox
except ImportError:
    _GymnasiumBox = None


class CompatBox:
    def __init__(self, low, high, shape, dtype=np.float32, seed=None):
        self.shape = tuple(shape)
        self.dtype = np.dtype(dtype)
        self.low = np.full(self.shape, low, dtype=self.dtype)
        self.high = np.full(self.shape, high, dtype=self.dtype)
        self._rng = np.random.default_rng(seed)

    def seed(self, seed=None):
        self._rng = np.random.default_rng(seed)
        return [seed]

    def sample(self, mask=None):
        return self._rng.uniform(self.low, self.high, size=self.shape).astype(self.dtype)

    def contains(self, x):
        x = np.asarray(x)
        return (x.shape == self.shape and np.can_cast(x.dtype, self.dtype)
                and bool(np.all(x >= self.low)) and bool(np.all(x <= self.high)))

    __contains__ = contains

    def __repr__(self):
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"

    def __eq__(self, other):
        return (isinstance(other, CompatBox) and self.shape == other.shape and self.dtype == other.dtype
                and np.array_equal(self.low, other.low) and np.array_equal(self.high, other.high))


Box = _GymnasiumBox if _GymnasiumBox is not None else CompatBox
