"""The ctypes signatures of the FMI 2.0 functions the raw benches call
(bench_steps.py, bench_dostep.py): one place, so both bind them alike."""

import ctypes
from ctypes import POINTER, c_char_p, c_double, c_int, c_uint, c_void_p


def bind(so, callbacks_type):
    """Loads the binary `so` and declares the signatures; `callbacks_type` is
    the caller's fmi2CallbackFunctions structure."""
    lib = ctypes.CDLL(so)
    lib.fmi2Instantiate.restype = c_void_p
    lib.fmi2Instantiate.argtypes = [c_char_p, c_int, c_char_p, c_char_p, POINTER(callbacks_type), c_int, c_int]
    for name in ("fmi2EnterInitializationMode", "fmi2ExitInitializationMode", "fmi2Terminate"):
        getattr(lib, name).argtypes = [c_void_p]
    lib.fmi2SetupExperiment.argtypes = [c_void_p, c_int, c_double, c_double, c_int, c_double]
    lib.fmi2SetReal.argtypes = [c_void_p, POINTER(c_uint), ctypes.c_size_t, POINTER(c_double)]
    lib.fmi2GetReal.argtypes = lib.fmi2SetReal.argtypes
    lib.fmi2DoStep.argtypes = [c_void_p, c_double, c_double, c_int]
    lib.fmi2FreeInstance.argtypes = [c_void_p]
    lib.fmi2FreeInstance.restype = None
    return lib
