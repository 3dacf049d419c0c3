"""quadlab — quadrotor identification, control design and simulation, from Python.

The functions are the C++ library's (include/quadlab/...), bound with pybind11 in
python/quadlab_py.cc; matrices are numpy arrays in and out. Errors:

* ``quadlab.InputError`` (a ``ValueError``): the data given is wrong (shape, value, file).
* ``quadlab.NumericalError`` (a ``RuntimeError``): well-formed input that cannot be computed
  reliably (e.g. a plant that is not stabilizable).

Example::

    import numpy as np, quadlab
    sys = quadlab.StateSpace([[0, 1], [0, 0]], [[0], [1]], [[1, 0]], [[0]])
    K = quadlab.place(sys.A, sys.B, [-2 + 1j, -2 - 1j]).K
    info = quadlab.stepinfo(quadlab.state_feedback(sys, K))
"""
from ._quadlab import *  # noqa: F401,F403
from ._quadlab import InputError, NumericalError, __version__  # noqa: F401
