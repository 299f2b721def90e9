"""The cost of calling idmpc from Python: one rnea call on ANYmal through the bindings (timeit)
against the same call in a C++ loop (idmpc._rnea_loop), measured interleaved in this process.
Prints the medians over the rounds and the overhead, the Python call's time above the C++ one.

    PYTHONPATH=build/python /usr/bin/python3 bench/python/rnea_overhead.py [rounds]
"""
import statistics
import sys
import timeit

import numpy as np

import idmpc

model = idmpc.load_model("anymal")
data = idmpc.Data(model)
q = idmpc.random_configuration(model, seed=1)
v, a = np.linspace(-1, 1, model.nv), np.linspace(1, -1, model.nv)
rounds, calls = int(sys.argv[1]) if len(sys.argv) > 1 else 15, 20000
python_us, cpp_us = [], []
for _ in range(rounds):
    python_us.append(1e6 * timeit.timeit(lambda: idmpc.rnea(model, data, q, v, a), number=calls) / calls)
    cpp_us.append(1e6 * idmpc._rnea_loop(model, data, q, v, a, calls))
# timeit's lambda adds one Python call of its own: timed alone and taken out.
empty_us = statistics.median(1e6 * timeit.timeit(lambda: None, number=calls) / calls for _ in range(rounds))
py, cpp = statistics.median(python_us), statistics.median(cpp_us)
print(f"rnea on ANYmal (nv = {model.nv}), medians of {rounds} rounds of {calls} calls:")
print(f"  Python call (idmpc.rnea)  {py:.3f} us  (timeit's own lambda call, {empty_us:.3f} us, taken out: {py - empty_us:.3f} us)")
print(f"  C++ call (rnea in a loop) {cpp:.3f} us")
print(f"  overhead                  {py - empty_us - cpp:.3f} us per call")
