# SPDX-License-Identifier: BSD-2-Clause
"""fmutest.py -- helpers of the FMU tests (tests/fmu/*.sh): load build's
msk.fmu through FMPy with a logger that keeps the messages."""
import math
import os
import sys

from ctypes import byref
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE,
                       fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE, calloc, free)
from fmpy.logging import addLoggerProxy

FMU = os.environ.get("MSK_FMU", "msk.fmu")
_md = None
_dir = None
_logs = {}


# one logger for every instance (FMPy's varargs proxy keeps one Python
# logger per process): the messages go to the log of the instance named
def _logger(env, inst, status, cat, msg):
    _logs.setdefault(inst.decode("utf-8", "replace"), []).append((status, msg.decode("utf-8", "replace")))


_cb = fmi2CallbackFunctions()
_cb.logger = fmi2CallbackLoggerTYPE(_logger)
_cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
_cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
addLoggerProxy(byref(_cb))


def md():
    global _md, _dir
    if _md is None:
        _md = read_model_description(FMU)
        _dir = extract(FMU)
    return _md


class Inst:
    """One instance; .log holds (status, message) of every logged message."""
    n = 0

    def __init__(self, name=None, real=None, boolean=None):
        m = md()
        Inst.n += 1
        self.log = []
        self.vr = {v.name: v.valueReference for v in m.modelVariables}
        self.var = {v.name: v for v in m.modelVariables}

        self.name = name or "msk%d" % Inst.n
        _logs[self.name] = self.log
        self.f = FMU2Slave(guid=m.guid, unzipDirectory=_dir, modelIdentifier="msk",
                           instanceName=self.name)
        self.f.instantiate(callbacks=_cb, loggingOn=True)
        self.f.setupExperiment(startTime=0)
        self.f.enterInitializationMode()
        if real:
            self.set(real)
        if boolean:
            self.f.setBoolean([self.vr[k] for k in boolean], list(boolean.values()))
        self.t = 0.0

    def set(self, d):
        self.f.setReal([self.vr[k] for k in d], [float(v) for v in d.values()])

    def get(self, names):
        return self.f.getReal([self.vr[k] for k in names])

    def init_done(self):
        self.f.exitInitializationMode()

    def step(self, h):
        self.f.doStep(currentCommunicationPoint=self.t, communicationStepSize=h)
        self.t += h

    def close(self):
        self.f.terminate()
        self.f.freeInstance()


def read_tsv(path):
    """the # header's names (units dropped) and the rows of a TSV table"""
    names, rows = None, []
    with open(path) as fp:
        for line in fp:
            if line.startswith("##"):
                continue
            if line.startswith("#"):
                names = [c.split("[")[0] for c in line[1:].strip().split("\t")]
                continue
            if line.strip():
                rows.append([float(x) for x in line.split("\t")])
    return names, rows


def feed(inst, names, rows, h, tend):
    """simulate's input rule: over the step [t - h, t] the input at its
    midpoint (linear interpolation of the rows), started from the first row;
    the excitation and joint torque columns; yields (t, inst) after every step"""
    mus = [(i, n) for i, n in enumerate(names) if n.endswith(".excitation") or n.endswith(".torque")]
    vrs = [inst.vr[n] for _, n in mus]
    r0 = r1 = rows[0]
    k = 0
    inst.f.setReal(vrs, [r1[i] for i, _ in mus])
    inst.init_done()
    t0 = rows[0][0]
    nstep = int(math.floor((tend - t0) / h + 0.5))
    for n in range(1, nstep + 1):
        t = t0 + n * h
        tm = t - 0.5 * h
        while k + 1 < len(rows) and r1[0] < tm - 1e-9:
            k += 1
            r0, r1 = r1, rows[k]
        if r1[0] > r0[0]:
            w = (tm - r0[0]) / (r1[0] - r0[0])
            if w < 0:
                w = 0
            u = [r0[i] + w * (r1[i] - r0[i]) for i, _ in mus]
        else:
            u = [r1[i] for i, _ in mus]
        inst.f.setReal(vrs, u)
        inst.last_u = dict(zip([n for _, n in mus], u))
        inst.step(h)
        yield t, inst


def expect_error(inst, what, fn, pattern):
    """fn() must raise the FMI error status and log a message with pattern"""
    n0 = len(inst.log)
    try:
        fn()
    except FMICallException as e:
        msgs = [m for _, m in inst.log[n0:]]
        if not any(pattern in m for m in msgs):
            sys.exit("FAIL: %s: logged %r, want %r" % (what, msgs, pattern))
        if not any(st == 3 for st, _ in inst.log[n0:]):
            sys.exit("FAIL: %s: no message with status fmi2Error" % what)
        print("ok - %s -> fmi2Error, logged '%s'" % (what, msgs[-1]))
        return
    sys.exit("FAIL: %s: no error" % what)
