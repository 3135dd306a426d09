"""omniwbc: whole-body modelling, control and human safety for omnidirectional
(mecanum) mobile manipulators. The library's C++ names in snake_case, numpy
in and out (docs/python.md).

    import omniwbc as ow
    model = ow.load_robot("robots/rbkairos_panda.yaml")
    data = ow.Data(model)
    ow.compute_all_terms(model, data, q, qd)
    data.M, data.bias, data.J          # read-only views
"""
from ._omniwbc import *  # noqa: F401,F403
from ._omniwbc import __doc__  # noqa: F401

__version__ = "0.1.0"
