"""Cross-checks of our FMUs and our master against FMPy, an independent FMI host.

    crosscheck.py validate FMU [FMU ...]
        `fmpy validate` on each FMU: zero problems.

    crosscheck.py standalone --cosim PATH SYSTEM.toml [SYSTEM.toml ...]
        Single-FMU systems (inputs from [[input]] CSV files) run with `cosim run` and with
        `fmpy.simulate_fmu` (output interval = the system's step, inputs from the same CSV):
        every recorded variable must agree to 1e-12 relative. The two record a row at
        t + h differently: cosim after setting the inputs for the next step, FMPy before.
        So inputs are compared one row apart (FMPy's row k+1 holds the value cosim shows at
        row k), and when inputs vary, outputs that depend directly on them (ModelStructure
        dependencies) are not compared: FMPy records them with the previous step's inputs.

    crosscheck.py ssp --cosim PATH SYSTEM.toml [SYSTEM.toml ...]
        Exports each system with `cosim export-ssp`, checks the package against the SSP
        schema (fmpy.ssp.ssd.read_ssd), runs it with `cosim run PACKAGE.ssp` and with
        `fmpy.ssp.simulation.simulate_ssp`, and compares. FMPy's SSP loop is Jacobi with every
        input at 0 for the first step, plain copies along connections (it ignores
        LinearTransformation) and the parameters passed to it separately; it labels a row with
        the time the step started. So the systems compared use unit gains and
        `initial_exchange = false`, FMPy gets the package's own parameter sets, and FMPy's row
        k is compared with cosim's row k + 1.

    crosscheck.py container --cosim PATH SYSTEM.toml [SYSTEM.toml ...]
        Builds each system into one container FMU with fmu-manipulation-toolbox's
        `fmucontainer` (its embedded FMUs, links, start values, and every linked output
        exposed), simulates the container with fmpy.simulate_fmu, and compares with
        `cosim run` (Jacobi). The container steps its FMUs Jacobi-style from the outputs of
        the previous communication point, like cosim, so the results must agree to 1e-12
        relative; its links have no gains, so the systems use unit gains.

    crosscheck.py master --cosim PATH SYSTEM.toml [SYSTEM.toml ...]
        Runs each system with `cosim run` and with a Python master built on FMPy's
        `FMU2Slave` that implements Jacobi and Gauss-Seidel with exactly the semantics of
        ours: start values before initialization, the initial exchange after it, connections
        `to = gain * from + offset`, communication points `start + n h` ending exactly at the
        stop time, Jacobi (every FMU steps, then all inputs are set) or Gauss-Seidel (in
        order, each FMU with its predecessors' fresh outputs), and a clean stop at
        fmi2LastSuccessfulTime when an FMU returns fmi2Discard with fmi2Terminated. Both call
        the same deterministic FMUs, so the CSVs must agree to 1e-12 relative (they should be
        bit-identical).

Every mismatch prints the variable, time and both values; the exit status is non-zero when
any check fails.
"""

import argparse
import csv
import math
import os
import subprocess
import sys
import tempfile
import tomllib

import numpy as np
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave

TOLERANCE = 1e-12
FMI2_DISCARD = 2
FMI2_TERMINATED = 3
FMI2_LAST_SUCCESSFUL_TIME = 2


def validate(paths):
    ok = True
    cli = os.path.join(os.path.dirname(sys.executable), "fmpy")
    for path in paths:
        run = subprocess.run([cli, "validate", path], capture_output=True, text=True)
        text = (run.stdout + run.stderr).strip()
        passed = run.returncode == 0 and "No problems found." in text
        print(f"fmpy validate {os.path.basename(path)}: {text}")
        ok &= passed
    return ok


def communication_points(start, stop, step):
    """The master's grid: start + n h, the last step shortened to end at stop."""
    whole = math.floor((stop - start) / step * (1.0 + 1e-12))
    last_full = start + whole * step
    remainder = stop - last_full
    extra = remainder > 1e-9 * step
    for n in range(whole):
        time = start + n * step
        following = stop if (n + 1 == whole and not extra) else start + (n + 1) * step
        yield time, following - time
    if extra:
        yield last_full, remainder


class Instance:
    """One FMU instance with its variables by name."""

    def __init__(self, name, fmu_path, unpack_root):
        self.name = name
        self.description = read_model_description(fmu_path)
        directory = extract(fmu_path, unzipdir=os.path.join(unpack_root, name))
        self.slave = FMU2Slave(
            guid=self.description.guid,
            unzipDirectory=directory,
            modelIdentifier=self.description.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.variables = {v.name: v for v in self.description.modelVariables}

    def get(self, name):
        v = self.variables[name]
        if v.type == "Real":
            return self.slave.getReal([v.valueReference])[0]
        if v.type in ("Integer", "Enumeration"):
            return self.slave.getInteger([v.valueReference])[0]
        if v.type == "Boolean":
            return int(self.slave.getBoolean([v.valueReference])[0])
        return self.slave.getString([v.valueReference])[0].decode()

    def set(self, name, value):
        v = self.variables[name]
        if v.type == "Real":
            self.slave.setReal([v.valueReference], [float(value)])
        elif v.type in ("Integer", "Enumeration"):
            self.slave.setInteger([v.valueReference], [int(value)])
        elif v.type == "Boolean":
            self.slave.setBoolean([v.valueReference], [bool(value)])
        else:
            self.slave.setString([v.valueReference], [str(value)])

    def enumeration_value(self, name, item):
        declared = self.variables[name].declaredType
        for entry in declared.items:
            if entry.name == item:
                return int(entry.value)
        raise ValueError(f"{self.name}.{name}: no item {item}")


class PythonMaster:
    """Jacobi / Gauss-Seidel on FMU2Slave with the semantics of `cosim run`."""

    def __init__(self, system_file, unpack_root, stop_time=None, sets=()):
        with open(system_file, "rb") as f:
            system = tomllib.load(f)
        base = os.path.dirname(os.path.abspath(system_file))
        self.start = float(system.get("start_time", 0.0))
        self.stop = float(system["stop_time"] if stop_time is None else stop_time)
        self.step = float(system["step"])
        self.algorithm = system.get("algorithm", "jacobi")
        self.instances = []
        for spec in system["instance"]:
            instance = Instance(spec["name"], os.path.join(base, spec["fmu"]), unpack_root)
            instance.parameters = dict(spec.get("parameters", {}))
            for name, variable, value in sets:
                if name == spec["name"]:
                    instance.parameters[variable] = value
            self.instances.append(instance)
        self.by_name = {i.name: i for i in self.instances}
        names = [i.name for i in self.instances]
        self.order = [names.index(n) for n in system.get("order", names)]
        self.connections = []
        for c in system.get("connection", []):
            source, source_var = c["from"].split(".", 1)
            target, target_var = c["to"].split(".", 1)
            self.connections.append(
                (source, source_var, target, target_var, float(c.get("gain", 1.0)), float(c.get("offset", 0.0)))
            )
        self.outputs = {}
        self.initial_exchange = system.get("initial_exchange", True)
        self.signals = []
        for entry in system.get("input", []):
            names, data = read_signals(os.path.join(base, entry["file"]))
            for k, name in enumerate(names[1:], start=1):
                instance, variable = name.split(".", 1)
                self.signals.append((instance, variable, data[:, 0], data[:, k]))

    def signal_value(self, instance, variable, times, values, time):
        """cosim's input semantics (see master/src/signals.rs)."""
        after = int(np.searchsorted(times, time, side="right"))
        if after == 0:
            return values[0]
        real = self.by_name[instance].variables[variable].type == "Real"
        if after == len(times) or not real:
            return values[after - 1]
        t0, t1, v0, v1 = times[after - 1], times[after], values[after - 1], values[after]
        return v1 if t1 == t0 else v0 + (v1 - v0) * (time - t0) / (t1 - t0)

    def apply_signals(self, time, only=None):
        for instance, variable, times, values in self.signals:
            if only is None or instance == only:
                self.by_name[instance].set(variable, float(self.signal_value(instance, variable, times, values, time)))

    def initialize(self):
        for instance in self.instances:
            instance.slave.instantiate()
            instance.slave.setupExperiment(startTime=self.start, stopTime=self.stop)
            for name, value in sorted(instance.parameters.items()):
                if isinstance(value, str) and instance.variables[name].type == "Enumeration":
                    value = instance.enumeration_value(name, value)
                instance.set(name, value)
            instance.slave.enterInitializationMode()
            self.apply_signals(self.start, only=instance.name)
            instance.slave.exitInitializationMode()
        for instance in self.instances:
            self.read_outputs(instance.name)
        if self.initial_exchange:
            for instance in self.instances:
                self.write_inputs(instance.name)

    def read_outputs(self, name):
        for source, source_var, _, _, _, _ in self.connections:
            if source == name:
                self.outputs[(source, source_var)] = self.by_name[source].get(source_var)

    def write_inputs(self, name):
        for source, source_var, target, target_var, gain, offset in self.connections:
            if target == name:
                raw = self.outputs[(source, source_var)]
                value = gain * raw + offset if isinstance(raw, float) else raw
                self.by_name[target].set(target_var, value)

    def do_step(self, instance, time, step):
        """None when the step completed; the end time when the FMU ended the run."""
        try:
            instance.slave.doStep(time, step)
            return None
        except FMICallException as error:
            if error.status == FMI2_DISCARD and instance.slave.getBooleanStatus(FMI2_TERMINATED):
                return instance.slave.getRealStatus(FMI2_LAST_SUCCESSFUL_TIME)
            raise

    def advance(self, time, step):
        ended = None
        if self.algorithm == "jacobi":
            for instance in self.instances:
                at = self.do_step(instance, time, step)
                self.read_outputs(instance.name)
                ended = ended if ended is not None else at
        else:
            for position, index in enumerate(self.order):
                instance = self.instances[index]
                if position > 0:
                    self.write_inputs(instance.name)
                at = self.do_step(instance, time, step)
                self.read_outputs(instance.name)
                ended = ended if ended is not None else at
        if ended is None:
            for instance in self.instances:
                self.write_inputs(instance.name)
        return ended

    def run(self, columns):
        self.initialize()
        rows = [self.row(self.start, columns)]
        for time, step in communication_points(self.start, self.stop, self.step):
            ended = self.advance(time, step)
            if ended is None:
                self.apply_signals(time + step)
            rows.append(self.row(ended if ended is not None else time + step, columns))
            if ended is not None:
                break
        for instance in self.instances:
            instance.slave.terminate()
            instance.slave.freeInstance()
        return rows

    def row(self, time, columns):
        values = [time]
        for column in columns:
            name, variable = column.split(".", 1)
            values.append(self.by_name[name].get(variable))
        return values


def compare(label, ours, theirs, columns):
    if len(ours) != len(theirs):
        print(f"  {label}: {len(ours)} rows from cosim, {len(theirs)} from the Python master")
        return False, math.inf
    worst, ok = 0.0, True
    scale = [max(abs(float(r[k])) for r in ours) or 1.0 for k in range(len(columns) + 1)]
    for a, b in zip(ours, theirs):
        for k, (x, y) in enumerate(zip(a, b)):
            x, y = float(x), float(y)
            difference = abs(x - y) / scale[k]
            worst = max(worst, difference)
            if difference > TOLERANCE:
                name = "time" if k == 0 else columns[k - 1]
                print(f"  mismatch in {name} at t = {a[0]}: cosim {x!r}, Python master {y!r}")
                ok = False
    return ok, worst


def parse_set(text):
    """`instance.variable=value` of `--set`, the value read as TOML (else a string), as cosim does."""
    path, _, value = text.partition("=")
    instance, _, variable = path.strip().partition(".")
    if not (instance and variable and _):
        raise SystemExit(f"--set {text}: not instance.variable=value")
    value = value.strip()
    try:
        parsed = tomllib.loads(f"v = {value}")["v"]
    except tomllib.TOMLDecodeError:
        parsed = value
    return instance, variable, parsed


def master(cosim, systems, stop_time=None, sets=()):
    ok = True
    overrides = [] if stop_time is None else ["--stop-time", repr(stop_time)]
    for text in sets:
        overrides += ["--set", text]
    parsed_sets = [parse_set(text) for text in sets]
    for system_file in systems:
        with tempfile.TemporaryDirectory() as scratch:
            out = os.path.join(scratch, "cosim")
            run = subprocess.run(
                [cosim, "run", system_file, "--out", out, "--quiet", *overrides], capture_output=True, text=True
            )
            if run.returncode != 0:
                print(f"{system_file}: cosim failed: {run.stderr.strip()}")
                ok = False
                continue
            with open(os.path.join(out, "results.csv"), newline="") as f:
                table = list(csv.reader(f))
            columns, ours = table[0][1:], table[1:]
            theirs = PythonMaster(system_file, scratch, stop_time, parsed_sets).run(columns)
            passed, worst = compare(os.path.basename(system_file), ours, theirs, columns)
            identical = all(float(x) == float(y) for a, b in zip(ours, theirs) for x, y in zip(a, b))
            verdict = "bit-identical" if identical else f"max relative difference {worst:.2e}"
            print(
                f"{os.path.basename(system_file)}: cosim vs FMPy FMU2Slave master, {len(ours)} rows x "
                f"{len(columns)} columns: {verdict} {'ok' if passed else 'FAILED'}"
            )
            ok &= passed
    return ok


def run_cosim(cosim, system_file, scratch):
    """Runs cosim; returns (columns, rows) of its results, or None when it failed."""
    out = os.path.join(scratch, "cosim")
    run = subprocess.run([cosim, "run", system_file, "--out", out, "--quiet"], capture_output=True, text=True)
    if run.returncode != 0:
        print(f"{system_file}: cosim failed: {run.stderr.strip()}")
        return None
    with open(os.path.join(out, "results.csv"), newline="") as f:
        table = list(csv.reader(f))
    return table[0][1:], table[1:]


def read_signals(path):
    """A CSV of time + instance.variable columns as {variable: (times, values)}."""
    with open(path, newline="") as f:
        table = list(csv.reader(f))
    names = [h.strip() for h in table[0]]
    data = np.array([[float(c) for c in row] for row in table[1:]])
    return names, data


def standalone(cosim, systems):
    ok = True
    for system_file in systems:
        with open(system_file, "rb") as f:
            system = tomllib.load(f)
        base = os.path.dirname(os.path.abspath(system_file))
        (spec,) = system["instance"]
        fmu = os.path.join(base, spec["fmu"])
        description = read_model_description(fmu)
        variables = {v.name: v for v in description.modelVariables}
        start_values = {}
        for name, value in spec.get("parameters", {}).items():
            declared = variables[name].declaredType
            if isinstance(value, str) and declared is not None and declared.items:
                value = next(int(i.value) for i in declared.items if i.name == value)
            start_values[name] = value
        signals = None
        for entry in system.get("input", []):
            names, data = read_signals(os.path.join(base, entry["file"]))
            fields = [("time", np.float64)] + [(n.split(".", 1)[1], np.float64) for n in names[1:]]
            signals = np.array([tuple(row) for row in data], dtype=fields)
        with tempfile.TemporaryDirectory() as scratch:
            result = run_cosim(cosim, system_file, scratch)
            if result is None:
                ok = False
                continue
            columns, ours = result
            wanted = [c.split(".", 1)[1] for c in columns]
            theirs = simulate_fmu(
                fmu,
                start_time=float(system.get("start_time", 0.0)),
                stop_time=float(system["stop_time"]),
                output_interval=float(system["step"]),
                start_values=start_values,
                input=signals,
                output=wanted,
            )
            rows = [[row["time"]] + [row[name] for name in wanted] for row in theirs]
            inputs = {v.name for v in description.modelVariables if v.causality == "input"}
            feedthrough = {
                u.variable.name
                for u in description.outputs
                if signals is not None and (u.dependencies is None or u.dependencies)
            }
            steady = [k for k, name in enumerate(wanted) if name not in inputs and name not in feedthrough]
            held = [k for k, name in enumerate(wanted) if name in inputs]
            pick = lambda table, keys: [[row[0]] + [row[k + 1] for k in keys] for row in table]
            passed, worst = compare(
                os.path.basename(system_file), pick(ours, steady), pick(rows, steady), [columns[k] for k in steady]
            )
            shifted_ours = [[b[0]] + a[1:] for a, b in zip(pick(ours, held)[:-1], pick(rows, held)[1:])]
            passed_inputs, worst_inputs = compare(
                os.path.basename(system_file), shifted_ours, pick(rows, held)[1:], [columns[k] for k in held]
            )
            passed &= passed_inputs and len(ours) == len(rows)
            worst = max(worst, worst_inputs)
            print(
                f"{os.path.basename(system_file)}: cosim vs fmpy.simulate_fmu, {len(ours)} rows, "
                f"{len(steady)} outputs and {len(held)} inputs compared ({len(columns) - len(steady) - len(held)} "
                f"feedthrough outputs skipped): max relative difference {worst:.2e} {'ok' if passed else 'FAILED'}"
            )
            ok &= passed
    return ok


def ssp(cosim, systems):
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import Parameter, ParameterSet, read_ssd

    ok = True
    for system_file in systems:
        with open(system_file, "rb") as f:
            system = tomllib.load(f)
        with tempfile.TemporaryDirectory() as scratch:
            package = os.path.join(scratch, "system.ssp")
            export = subprocess.run([cosim, "export-ssp", system_file, package], capture_output=True, text=True)
            if export.returncode != 0:
                print(f"{system_file}: export-ssp failed: {export.stderr.strip()}")
                ok = False
                continue
            ssd = read_ssd(package)  # validates SystemStructure.ssd against the SSP 1.0 schema
            parameters = [
                Parameter(name=f"{component.name}.{p.name}", type=p.type, value=float(p.value) if p.type == "Real" else p.value)
                for component in ssd.system.elements
                for binding in component.parameterBindings
                for values in binding.parameterValues
                for p in values.parameters
            ]
            result = run_cosim(cosim, package, scratch)
            if result is None:
                ok = False
                continue
            columns, ours = result
            theirs = simulate_ssp(
                package,
                start_time=float(system.get("start_time", 0.0)),
                stop_time=float(system["stop_time"]),
                step_size=float(system["step"]),
                parameter_set=ParameterSet(parameters=parameters),
            )
            shared = [c for c in columns if c in theirs.dtype.names]
            keys = [columns.index(c) for c in shared]
            count = min(len(ours) - 1, len(theirs))
            ours_shifted = [[ours[k + 1][0]] + [ours[k + 1][j + 1] for j in keys] for k in range(count)]
            theirs_rows = [[ours[k + 1][0]] + [theirs[k][c] for c in shared] for k in range(count)]
            passed, worst = compare(os.path.basename(system_file), ours_shifted, theirs_rows, shared)
            print(
                f"{os.path.basename(system_file)}: exported SSP (schema ok), cosim vs fmpy simulate_ssp, "
                f"{count} steps x {len(shared)} connectors (FMPy ran {len(theirs)} steps): "
                f"max relative difference {worst:.2e} {'ok' if passed else 'FAILED'}"
            )
            ok &= passed
    return ok


def container(cosim, systems):
    import json
    import shutil

    ok = True
    tool = os.path.join(os.path.dirname(sys.executable), "fmucontainer")
    for system_file in systems:
        with open(system_file, "rb") as f:
            system = tomllib.load(f)
        base = os.path.dirname(os.path.abspath(system_file))
        with tempfile.TemporaryDirectory() as scratch:
            names = [spec["name"] for spec in system["instance"]]
            paths, starts = {}, []
            for spec in system["instance"]:
                source = os.path.join(base, spec["fmu"])
                copy = os.path.basename(source)
                shutil.copy(source, os.path.join(scratch, copy))
                paths[f"{spec['name']}.fmu"] = copy
                for name, value in spec.get("parameters", {}).items():
                    starts.append([f"{spec['name']}.fmu", name, repr(float(value))])
            links, exposed = [], []
            for c in system.get("connection", []):
                if float(c.get("gain", 1.0)) != 1.0 or float(c.get("offset", 0.0)) != 0.0:
                    raise SystemExit(f"{system_file}: fmucontainer links have no gain or offset")
                source, source_var = c["from"].split(".", 1)
                target, target_var = c["to"].split(".", 1)
                links.append([f"{source}.fmu", source_var, f"{target}.fmu", target_var])
                port = f"{source}__{source_var}"
                if [f"{source}.fmu", source_var, port] not in exposed:
                    exposed.append([f"{source}.fmu", source_var, port])
            description = {
                "name": "container.fmu",
                "step_size": float(system["step"]),
                "fmu": [f"{n}.fmu" for n in names],
                "path": paths,
                "link": links,
                "start": starts,
                "output": exposed,
            }
            with open(os.path.join(scratch, "container.json"), "w") as f:
                json.dump(description, f)
            build = subprocess.run(
                [tool, "-container", "container.json", "-fmu-directory", scratch],
                capture_output=True,
                text=True,
                cwd=scratch,
            )
            packaged = os.path.join(scratch, "container.fmu")
            if build.returncode != 0 or not os.path.exists(packaged):
                print(f"{system_file}: fmucontainer failed: {build.stdout[-2000:]}{build.stderr[-2000:]}")
                ok = False
                continue
            result = run_cosim(cosim, system_file, scratch)
            if result is None:
                ok = False
                continue
            columns, ours = result
            ports = [port for _, _, port in exposed]
            theirs = simulate_fmu(
                packaged,
                stop_time=float(system["stop_time"]),
                output_interval=float(system["step"]),
                output=ports,
            )
            wanted = [port.replace("__", ".", 1) for port in ports]
            keys = [columns.index(w) for w in wanted]
            count = min(len(ours), len(theirs))
            ours_rows = [[row[0]] + [row[k + 1] for k in keys] for row in ours[:count]]
            theirs_rows = [[row["time"]] + [row[p] for p in ports] for row in theirs[:count]]
            passed, worst = compare(os.path.basename(system_file), ours_rows, theirs_rows, wanted)
            passed &= len(ours) == len(theirs)
            print(
                f"{os.path.basename(system_file)}: fmucontainer container FMU in fmpy vs cosim, {count} rows x "
                f"{len(wanted)} outputs: max relative difference {worst:.2e} {'ok' if passed else 'FAILED'}"
            )
            ok &= passed
    return ok


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    commands = parser.add_subparsers(dest="command", required=True)
    validate_parser = commands.add_parser("validate")
    validate_parser.add_argument("fmus", nargs="+")
    for name in ("master", "standalone", "ssp", "container"):
        sub = commands.add_parser(name)
        sub.add_argument("--cosim", required=True)
        sub.add_argument("systems", nargs="+")
        if name == "master":
            sub.add_argument("--stop-time", type=float, help="override every system's stop time (s)")
            sub.add_argument(
                "--set", action="append", default=[], metavar="INSTANCE.VARIABLE=VALUE",
                help="override a parameter in every system that has the instance, as cosim run --set",
            )
    args = parser.parse_args()
    if args.command == "validate":
        ok = validate(args.fmus)
    elif args.command == "standalone":
        ok = standalone(args.cosim, args.systems)
    elif args.command == "ssp":
        ok = ssp(args.cosim, args.systems)
    elif args.command == "container":
        ok = container(args.cosim, args.systems)
    else:
        ok = master(args.cosim, args.systems, args.stop_time, args.set)
    print("cross-check:", "PASSED" if ok else "FAILED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
