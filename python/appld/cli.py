"""The ``appld`` command line (also ``python -m appld``).

Subcommands::

    appld simulate --world jackal_maze --demonstrator human|planted [--seed S] [-o demo.npz]
    appld simulate --run --world W --planner dwa|eband|dwb [--params P.yaml] [--seed S] [--time-limit T]
    appld import-bag BAG -o demo.npz [--scan /scan --odom /odom --cmd /cmd_vel --goal T|x,y[,yaw]
                                      --map T --joy T --header-stamps --laser-pose x,y,yaw
                                      --cmd-hold S --start T --end T --keep-idle]
    appld tune demo.npz [more.npz ...] --planner dwa -o model.json [--workers N] [--seed S]
               [--max-evals N] [--validate trials=3,candidates=8 | --no-validate]
    appld map demo.npz -o DIR [--resolution R] [--margin M]   (occupancy map of the scans)
    appld export model.json --format rosparam|nav2 -o DIR
    appld evaluate model.json --world jackal_maze [--demo demo.npz] [--trials N] [-o DIR]
    appld plot demo.npz model.json -o DIR [--world jackal_maze]
    appld reproduce [-o DIR] [--trials N] [--max-evals N]   (the main job: both experiments; alias: demo)
                    [--planner dwa|dwb]   (the maze experiment's planner)
    appld benchmark barn --barn-path barn.npz [--worlds test|all|0,6,12] [--trials N]
                         [--params default|model.json|params.yaml] [--planner dwa|eband|dwb]
                         [--workers N] -o DIR

Adding a subcommand is two functions: ``_add_<name>(subparsers)`` that builds its
subparser and ends with ``parser.set_defaults(func=_cmd_<name>)``, and ``_cmd_<name>(args)``
that does the work and returns an exit code; then list ``_add_<name>`` in
:data:`SUBCOMMANDS`.  Library errors need no handling there: :func:`main` turns a
``ValueError`` / ``TypeError`` (bad input) into ``appld: error: …`` and exit code 2, and a
failed run (:class:`~appld.sim.DemonstrationFailed`) into the same message with
exit code 1.  Heavy modules are imported inside the ``_cmd_`` functions so that ``appld
--help`` stays quick.
"""

from __future__ import annotations

import argparse
import contextlib
import functools
import math
import signal
import sys
from pathlib import Path

EXIT_OK = 0
EXIT_FAILED = 1  # the command ran but its run failed (collision, timeout, stuck)
EXIT_USAGE = 2  # bad input: arguments, files, parameter names (as argparse uses)


class CliError(ValueError):
    """A user-facing error raised by the CLI itself."""


# --------------------------------------------------------------------------------------------
# Shared helpers
# --------------------------------------------------------------------------------------------


def _world(name: str, world_seed: int):
    from appld.sim import make_world

    return make_world(name, world_seed)


def _load_yaml_mapping(path, what: str = "parameter file") -> dict:
    """A YAML mapping from ``path`` (safe_load), with friendly errors."""
    import yaml

    path = Path(path)
    if not path.is_file():
        raise CliError(f"{what} {str(path)!r} does not exist")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as e:
        raise CliError(f"{what} {str(path)!r} is not valid YAML: {e}".replace("\n", " ")) from e
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise CliError(
            f"{what} {str(path)!r} must hold a mapping of parameter names to values, "
            f"got {type(data).__name__}"
        )
    return data


def _flat_params(data: dict, kind: str, source: str) -> dict:
    """Checks a flat mapping name → number against planner ``kind``'s spec."""
    from appld.native.planning import param_vector

    out = {}
    for name, value in data.items():
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise CliError(f"{source}: parameter {name!r} must be a number, got {value!r}")
        out[str(name)] = float(value)
    param_vector(kind, out)  # unknown names → ValueError listing the known ones
    return out


def _summary(demo, out=None) -> None:
    """Prints a demonstration's duration, stream counts and rates, and per-region times."""
    import numpy as np

    out = out or sys.stdout

    def rate(times):
        return (len(times) - 1) / (times[-1] - times[0]) if len(times) > 1 and times[-1] > times[0] else 0.0

    print(f"duration   {demo.duration:.2f} s", file=out)
    print(
        f"scans      {len(demo.scan_times):6d}  ({rate(demo.scan_times):.1f} Hz, "
        f"{demo.ranges.shape[1]} beams)",
        file=out,
    )
    print(f"odometry   {len(demo.odom_times):6d}  ({rate(demo.odom_times):.1f} Hz)", file=out)
    print(f"commands   {len(demo.cmd_times):6d}  ({rate(demo.cmd_times):.1f} Hz)", file=out)
    dist = float(np.hypot(*np.diff(demo.poses[:, :2], axis=0).T).sum())
    print(f"path       {dist:.2f} m, mean speed {demo.velocities[:, 0].mean():.2f} m/s", file=out)
    print(f"goal       ({demo.goal[0]:.2f}, {demo.goal[1]:.2f}, {demo.goal[2]:.2f})", file=out)
    if demo.static_map is not None:
        print(f"map        {demo.static_map!r}", file=out)
    if demo.region_labels is not None:
        from appld.sim import region_spans

        print("regions    (ground truth)", file=out)
        for name, (t0, t1) in region_spans(demo).items():
            keep = (demo.odom_times >= t0) & (demo.odom_times < t1)
            v = demo.velocities[keep, 0].mean() if keep.any() else 0.0
            print(
                f"  {name:<12s} {t0:7.2f} – {t1:7.2f} s  ({t1 - t0:6.2f} s, mean speed {v:.2f} m/s)", file=out
            )


# --------------------------------------------------------------------------------------------
# simulate
# --------------------------------------------------------------------------------------------


def _add_simulate(subparsers) -> None:
    p = subparsers.add_parser(
        "simulate",
        help="record a simulated demonstration, or run a planner in closed loop",
        description="Record a demonstration in a simulated world (--demonstrator human|planted), "
        "or with --run drive the world with a planner and report the outcome.",
    )
    p.add_argument(
        "--world",
        default="jackal_maze",
        help="world name: jackal_maze, bwi_hallway, barn_<i> (default: jackal_maze)",
    )
    p.add_argument("--world-seed", type=int, default=0, help="seed of the world's random parts (default 0)")
    p.add_argument("--seed", type=int, default=0, help="demonstrator / run seed (default 0)")
    p.add_argument(
        "--demonstrator",
        choices=("human", "planted"),
        default="human",
        help="who drives the demonstration (default: human)",
    )
    p.add_argument(
        "--run", action="store_true", help="closed-loop run of --planner instead of recording a demonstration"
    )
    p.add_argument(
        "--planner",
        choices=("dwa", "eband", "dwb"),
        default=None,
        help="planner for --run and --demonstrator planted "
        "(default: eband for the BWIBot worlds, dwa otherwise)",
    )
    p.add_argument(
        "--params",
        metavar="P.yaml",
        help="planner parameters: a flat YAML mapping name: value; for "
        "--demonstrator planted also a mapping region: {name: value}",
    )
    p.add_argument("--time-limit", type=float, default=None, help="seconds (default: 60 for --run)")
    p.add_argument("-o", "--output", metavar="demo.npz", help="where to save the demonstration")
    p.set_defaults(func=_cmd_simulate)


def _cmd_simulate(args) -> int:
    world = _world(args.world, args.world_seed)
    kind = args.planner or ("eband" if world.robot == "bwibot" else "dwa")
    if args.time_limit is not None and not args.time_limit > 0:
        raise CliError(f"--time-limit must be positive, got {args.time_limit}")
    if args.run:
        if args.output:
            raise CliError("--run reports an outcome; it does not write a demonstration (drop -o)")
        return _simulate_run(args, world, kind)
    return _simulate_demo(args, world, kind)


def _simulate_run(args, world, kind) -> int:
    from appld.native.planning import LocalPlanner
    from appld.native.simulator import RunConfig, Simulator

    params = _flat_params(_load_yaml_mapping(args.params), kind, args.params) if args.params else None
    planner = LocalPlanner(params, kind=kind)
    config = RunConfig(time_limit=args.time_limit or 60.0, seed=args.seed)
    result = Simulator(world).run(planner, world.start, world.goal, config)
    x, y = result.odom[-1, 1:3]
    print(
        f"world      {world.name} ({world.robot}), planner {kind}"
        + (f", params from {args.params}" if args.params else ", default params")
    )
    print(f"outcome    {result.outcome}")
    print(f"time       {result.time:.2f} s")
    miss = math.hypot(x - world.goal[0], y - world.goal[1])
    print(f"final      ({x:.2f}, {y:.2f}), {miss:.2f} m from the goal")
    return EXIT_OK if result.success else EXIT_FAILED


def _simulate_demo(args, world, kind) -> int:
    from appld import sim as demonstrators

    if args.output:
        parent = Path(args.output).resolve().parent
        if not parent.is_dir():
            raise CliError(f"output directory {str(parent)!r} does not exist")
    if args.demonstrator == "human":
        if args.params:
            raise CliError("--params applies to --run and --demonstrator planted, not to the human")
        demo = demonstrators.human(world, seed=args.seed, time_limit=args.time_limit)
        who = "human-like teleoperator"
    else:
        params = None
        if args.params:
            data = _load_yaml_mapping(args.params)
            names = set(world.region_names())
            if data and all(isinstance(v, dict) for v in data.values()):
                unknown = set(data) - names
                if unknown:
                    raise CliError(
                        f"{args.params}: unknown regions {sorted(unknown)} "
                        f"(regions of {world.name}: {', '.join(world.region_names())})"
                    )
                params = {r: _flat_params(v, kind, f"{args.params} [{r}]") for r, v in data.items()}
            else:
                flat = _flat_params(data, kind, args.params)
                params = dict.fromkeys(names, flat)
        elif kind == "dwa" and world.name == "jackal_maze":
            params = demonstrators.PLANTED_DWA_PARAMS
        from appld.native.simulator import RunConfig

        config = RunConfig(time_limit=args.time_limit or 180.0, seed=args.seed)
        demo = demonstrators.planted(world, params, planner=kind, seed=args.seed, config=config)
        who = f"planted {kind}" + (
            " (PLANTED_DWA_PARAMS)"
            if params is demonstrators.PLANTED_DWA_PARAMS
            else (f" ({args.params})" if args.params else " (defaults)")
        )
    print(f"world      {world.name} ({world.robot}), demonstrator: {who}, seed {args.seed}")
    _summary(demo)
    if args.output:
        demo.save(args.output)
        print(f"saved      {args.output}")
    return EXIT_OK


# --------------------------------------------------------------------------------------------
# import-bag
# --------------------------------------------------------------------------------------------


def _add_import_bag(subparsers) -> None:
    p = subparsers.add_parser(
        "import-bag",
        help="convert a ROS bag into a demonstration (.npz)",
        description="Read a ROS 1 .bag file or a ROS 2 bag directory into a demonstration: scans "
        "moved into the base frame, sparse (keyboard) commands held between messages, idle ends "
        "trimmed, data-quality problems reported.",
    )
    p.add_argument("bag", metavar="BAG", help="ROS 1 .bag file or ROS 2 bag directory")
    p.add_argument("-o", "--output", metavar="demo.npz", required=True, help="where to save it")
    p.add_argument("--scan", default="/scan", help="LaserScan topic (default /scan)")
    p.add_argument("--odom", default="/odom", help="Odometry topic (default /odom)")
    p.add_argument("--cmd", default="/cmd_vel", help="Twist/TwistStamped command topic (default /cmd_vel)")
    p.add_argument("--joy", default=None, help="Joy topic to read commands from instead of --cmd")
    p.add_argument(
        "--goal",
        default=None,
        metavar="TOPIC|x,y[,yaw]",
        help="PoseStamped goal topic, or the goal's coordinates in the odometry frame "
        "(default: the final pose)",
    )
    p.add_argument("--map", default=None, help="OccupancyGrid topic for the static map")
    p.add_argument(
        "--header-stamps",
        action="store_true",
        help="time stamps from header.stamp instead of the receive time",
    )
    p.add_argument(
        "--laser-pose",
        default=None,
        metavar="x,y,yaw",
        help="the laser's mount in the base frame (m, m, rad), instead of the bag's /tf_static and /tf",
    )
    p.add_argument(
        "--cmd-hold",
        type=float,
        default=None,
        metavar="SECONDS",
        help="hold each command at most this long (the base's cmd_vel timeout); 0 keeps the messages "
        "as recorded (default: sparse commands hold until the next one or until the robot rests 0.5 s)",
    )
    p.add_argument(
        "--start",
        type=float,
        default=None,
        metavar="T",
        help="cut before T s from the recording's first sample",
    )
    p.add_argument(
        "--end", type=float, default=None, metavar="T", help="cut after T s from the recording's first sample"
    )
    p.add_argument("--keep-idle", action="store_true", help="do not trim idle time at the ends")
    p.set_defaults(func=_cmd_import_bag)


def _cmd_import_bag(args) -> int:
    import os
    import warnings

    from appld.io import read_bag

    output = Path(args.output)
    if output.is_dir():
        raise CliError(f"output {str(output)!r} is a directory; give the demonstration .npz file to write")
    if output.suffix in (".bag", ".json", ".yaml", ".db3", ".mcap"):
        raise CliError(f"output {str(output)!r} ends in {output.suffix}: the output is a demonstration .npz")
    parent = output.resolve().parent
    if not parent.is_dir():
        raise CliError(f"output directory {str(parent)!r} does not exist")
    if not os.access(parent, os.W_OK):
        raise CliError(f"output directory {str(parent)!r} is not writable")
    goal_topic, goal_pose = None, None
    if args.goal is not None:
        # A ROS name starts with a letter, "/" or "~"; coordinates start with a digit, sign or dot.
        if args.goal[:1].isdigit() or args.goal[:1] in "+-.":
            goal_pose = args.goal
        else:
            goal_topic = args.goal
    laser_pose = None
    if args.laser_pose is not None:
        laser_pose = args.laser_pose.split(",")
        if len(laser_pose) != 3:
            raise CliError(f"--laser-pose must be x,y,yaw, got {args.laser_pose!r}")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # each one is in meta["import"]["warnings"], printed below
        demo = read_bag(
            args.bag,
            scan=args.scan,
            odom=args.odom,
            cmd=args.cmd,
            goal=goal_topic,
            map=args.map,
            joy=args.joy,
            use_header_stamps=args.header_stamps,
            laser_pose=laser_pose,
            cmd_hold=args.cmd_hold,
            trim_idle=not args.keep_idle,
            start=args.start,
            end=args.end,
            goal_pose=goal_pose,
        )
    info = demo.meta["import"]
    print(f"bag        {args.bag}")
    print(
        f"topics     scan {args.scan}, odom {args.odom}, "
        + (f"joy {args.joy}" if args.joy else f"cmd {args.cmd}")
        + f", goal {goal_topic or '(none)'}, map {args.map or '(none)'}"
        + (", header stamps" if args.header_stamps else ", receive times")
    )
    mount = info["laser_mount"]
    print(
        f"laser      {mount['source']}"
        + (
            f": ({mount['x']:.3f}, {mount['y']:.3f}) m, yaw {mount['yaw']:.3f} rad"
            + (", upside down" if mount["upside_down"] else "")
            if "x" in mount
            else ""
        )
    )
    commands = info["commands"]
    print(
        f"commands   {commands['messages']} messages, {commands['rule']}; drive time scored "
        f"{100 * commands['scored_before']:.0f} % -> {100 * commands['scored_after']:.0f} %"
    )
    window = info["window"]
    print(
        f"kept       {window['start_s']:.2f} .. {window['end_s']:.2f} s of {window['recording_s']:.2f} s "
        f"(idle trimmed: {window['idle_leading_s']:.2f} s at the start, "
        f"{window['idle_trailing_s']:.2f} s at the end)"
    )
    goal = info["goal"]
    print(f"goal from  {goal['source']}")
    for message in info["warnings"]:
        print(f"appld: warning: {message}", file=sys.stderr)
    _summary(demo)
    demo.save(args.output)
    print(f"saved      {args.output}")
    return EXIT_OK


# --------------------------------------------------------------------------------------------
# Parser and entry point
# --------------------------------------------------------------------------------------------


def _add_tune(subparsers) -> None:
    p = subparsers.add_parser(
        "tune",
        help="learn parameters per context from a demonstration",
        description="Segment a demonstration (CHAMP), tune the planner per "
        "context with CMA-ES on the BC loss, train the context classifier, "
        "print the paper's Tables II and III (BC column) and write the model.",
    )
    p.add_argument(
        "demo",
        nargs="+",
        help="demonstration .npz (appld simulate / appld import-bag); several tune into one model",
    )
    p.add_argument("--planner", default="dwa", help="dwa, eband or dwb (default dwa)")
    robot = p.add_mutually_exclusive_group()
    robot.add_argument(
        "--robot",
        default=None,
        metavar="NAME|FILE",
        help="the robot that drove the demonstration: jackal, bwibot, or a profile file (YAML or "
        "JSON of the ROS keys; see the README). Default: the planner's robot (dwa, dwb: jackal, "
        "eband: bwibot)",
    )
    robot.add_argument(
        "--ros-params",
        nargs="+",
        default=None,
        metavar="YAML",
        help="the robot's own ROS parameter files (base_local_planner_params.yaml, "
        "costmap_common_params.yaml, nav2_params.yaml, ...): TrajectoryPlannerROS / EBandPlannerROS / "
        "FollowPath, footprint or robot_radius, footprint_padding, inflation_radius; unset keys take "
        "ROS's defaults",
    )
    p.add_argument("-o", "--output", default="model.json", help="model file to write")
    p.add_argument("--workers", type=int, default=None, help="threads (default: all cores)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--max-evals", type=int, default=120, help="CMA-ES evaluations per context")
    p.add_argument("--window", type=int, default=5, help="mode filter window p, in scans")
    _add_validate_flags(p)
    p.add_argument(
        "--force", action="store_true", help="write the model even when the loss did not change with θ"
    )
    p.set_defaults(func=_cmd_tune)


def _writable_file(path: str, what: str) -> None:
    """Refuses, before any work, a target that cannot be written as a file."""
    target = Path(path)
    if target.is_dir():
        raise CliError(f"{what} {path!r} is a directory, not a file")
    parent = target.parent if str(target.parent) else Path(".")
    if not parent.is_dir():
        raise CliError(f"the folder of {what} {path!r} does not exist")
    import os

    if not os.access(parent, os.W_OK):
        raise CliError(f"the folder of {what} {path!r} is not writable")


def _add_map(subparsers) -> None:
    p = subparsers.add_parser(
        "map",
        help="the occupancy map a demonstration's scans and odometry build",
        description="Build the log-odds occupancy grid of a demonstration's scans at its "
        "odometry poses (what tune validates on when the demonstration has no static map); "
        "write it as ROS map_server files (DIR/<demo>.pgm + .yaml) and a figure with the "
        "demonstrated path (DIR/<demo>_map.png).",
    )
    p.add_argument("demo", help="demonstration .npz")
    p.add_argument("-o", "--output", default=".", help="output folder")
    p.add_argument("--resolution", type=float, default=None, help="cell size in metres (default 0.05)")
    p.add_argument("--margin", type=float, default=None, help="metres mapped around the path (default 6)")
    p.set_defaults(func=_cmd_map)


def _cmd_map(args) -> int:
    import numpy as np

    from appld.demonstration import Demonstration
    from appld.io.map_server import save_map_server
    from appld.native.occupancy import occupancy_map
    from appld.paper.plots import plot_occupancy

    demo = Demonstration.load(args.demo)
    options = {k: v for k, v in (("resolution", args.resolution), ("margin", args.margin)) if v is not None}
    grid = occupancy_map(demo, **options)
    stem = Path(args.output) / Path(args.demo).stem
    pgm, yaml_path = save_map_server(grid, stem)
    png = plot_occupancy(
        grid, f"{stem}_map.png", poses=demo.poses, title=f"{Path(args.demo).name}: map of its scans"
    )
    cells = np.asarray(grid.occupancy)
    h, w = cells.shape
    print(f"map        {w} × {h} cells @ {grid.map_resolution:.3f} m")
    print(
        f"cells      {int((cells == 100).sum())} occupied, {int((cells == 0).sum())} free, "
        f"{int((cells == 255).sum())} unknown"
    )
    print(f"saved      {pgm}, {yaml_path}, {png}")
    return EXIT_OK


def _add_validate_flags(p) -> None:
    p.add_argument(
        "--validate",
        default="",
        metavar="KEY=VALUE,...",
        help="closed-loop validation of the tuned θs (on by default), e.g. trials=3,candidates=8 "
        "(keys: trials, candidates, min_distance, time_factor, time_margin, jitter, course, seed)",
    )
    p.add_argument("--no-validate", action="store_true", help="skip the closed-loop validation")


def _validation(args):
    """tune()'s `validate` from --validate / --no-validate (seeded with --seed unless the
    options say otherwise)."""
    from appld.learn.validate import ValidationConfig

    if args.no_validate and args.validate:
        raise ValueError("--validate and --no-validate contradict each other")
    return False if args.no_validate else ValidationConfig.parse(f"seed={args.seed},{args.validate}")


def _robot(args):
    """The robot profile of --robot / --ros-params, checked for the planner before any
    work; its ignored keys are reported."""
    from appld.robot import RobotProfile, robot_profile

    if args.ros_params:
        robot = RobotProfile.from_ros_params(args.ros_params)
    else:
        robot = robot_profile(args.robot, args.planner)
    robot.spec(args.planner)
    print(
        f"robot {robot.name!r}: footprint of {len(robot.footprint)} points, padding "
        f"{robot.footprint_padding:g} m, base {robot.limits['max_vel_x']:g} m/s, "
        f"{robot.limits['max_vel_theta']:g} rad/s"
    )
    for key in robot.ignored:
        print(f"  not modelled, ignored: {key}")
    return robot


class _Terminated(BaseException):
    """SIGTERM, raised in the main thread like Ctrl-C's KeyboardInterrupt, so that the same
    clean-up runs (a BaseException: nothing that catches Exception swallows it)."""


class _TuneProgress:
    """Where a tune is: the search running (its progress-bar label, e.g. "context 2/3")
    and the BC-loss evaluations done, counted through the bars `optimize` opens."""

    def __init__(self):
        self.stage = "before the first search"
        self.evaluations = 0

    def wrap(self, progress_bar):
        def counting_bar(total, desc, enabled, unit="eval"):
            self.stage = desc
            return _CountingBar(self, progress_bar(total, desc, enabled, unit), unit == "eval")

        return counting_bar


class _CountingBar:
    def __init__(self, progress, inner, counts):
        self.progress, self.inner, self.counts = progress, inner, counts

    def update(self, n):
        if self.counts:
            self.progress.evaluations += n
        if self.inner is not None:
            self.inner.update(n)

    def set_postfix(self, **kwargs):
        if self.inner is not None:
            self.inner.set_postfix(**kwargs)

    def close(self):
        if self.inner is not None:
            self.inner.close()


@contextlib.contextmanager
def _tune_progress():
    """Counts the tune's progress (see _TuneProgress) and turns SIGTERM into _Terminated
    while it runs. The count hooks appld.learn.optimize.progress_bar, the one place every
    search reports its evaluations, so that tune() itself needs no interface for it."""
    from appld.learn import optimize

    progress = _TuneProgress()

    def terminate(signum, frame):
        raise _Terminated()

    previous = signal.signal(signal.SIGTERM, terminate)
    real = optimize.progress_bar
    optimize.progress_bar = progress.wrap(real)
    try:
        yield progress
    finally:
        optimize.progress_bar = real
        signal.signal(signal.SIGTERM, previous)


def _reports_interrupts(command):
    """Ctrl-C or SIGTERM during `appld tune`: the model is written only once the tune is
    done (atomically, by Model.save), so an interrupted one leaves no model file; says
    where it stopped and exits 128 + the signal's number (130, 143) as a shell does."""

    @functools.wraps(command)
    def run(args) -> int:
        with _tune_progress() as progress:
            try:
                return command(args)
            except (KeyboardInterrupt, _Terminated) as e:
                sig = signal.SIGTERM if isinstance(e, _Terminated) else signal.SIGINT
                print(
                    f"appld: tune interrupted ({sig.name}) in {progress.stage}, after "
                    f"{progress.evaluations} evaluations; no model written to {args.output}",
                    file=sys.stderr,
                )
                return 128 + sig.value

    return run


@_reports_interrupts
def _cmd_tune(args) -> int:
    from appld.demonstration import Demonstration
    from appld.paper.report import loss_table, parameter_table, preset_rows, validation_summary
    from appld.tune import tune

    validate = _validation(args)
    _writable_file(args.output, "the model file")
    robot = _robot(args)
    demos = [Demonstration.load(path) for path in args.demo]
    demo = demos[0]
    model = tune(
        demos if len(demos) > 1 else demo,
        args.planner,
        robot=robot,
        seed=args.seed,
        workers=args.workers,
        max_evals=args.max_evals,
        window=args.window,
        validate=validate,
    )
    print(
        f"{len(model.contexts)} context(s) from {sum(d.duration for d in demos):.1f} s of demonstration "
        f"({len(demos)} file{'s' if len(demos) > 1 else ''}); "
        f"{sum(model.report['evaluations'])} evaluations in {model.report['wall_time']:.1f} s"
    )
    rows, columns = preset_rows(model, demo)
    table = "Table IV" if args.planner == "eband" else "Table II"
    print(f"\nParameters (the paper's {table})")
    print(parameter_table(model, rows))
    print("\nBC loss (the paper's Table III, BC column)" if args.planner == "dwa" else "\nBC loss")
    print(loss_table(model, columns))
    clf = model.report.get("classifier")
    if clf:
        print(
            f"\ncontext classifier: training accuracy {clf['train_accuracy']:.3f}, "
            f"held-out (time-blocked) {clf['heldout_accuracy']:.3f}"
        )
    if model.report.get("validation"):
        print("\nClosed-loop validation")
        print(validation_summary(model))
    if model.report.get("flat_loss") and not args.force:
        print(
            "appld: error: the BC loss did not change with θ in any search, so these parameters "
            "mean nothing; not writing the model (check the import: a mirrored laser, the robot "
            "inside obstacles, no motion), or give --force",
            file=sys.stderr,
        )
        return EXIT_FAILED
    model.save(args.output)
    print(f"\nmodel written to {args.output}")
    return EXIT_OK


# --------------------------------------------------------------------------------------------
# export
# --------------------------------------------------------------------------------------------

EXPORT_FORMATS = ("rosparam", "nav2")


def _add_export(subparsers) -> None:
    p = subparsers.add_parser(
        "export",
        help="write a model's parameters per context for the robot",
        description="Export a tuned model: --format rosparam writes one YAML per context plus "
        "default.yaml, no_context.yaml and index.yaml into DIR, each loadable with "
        "`rosparam load FILE /move_base`; --format nav2 (DWB models) writes ROS 2 parameter "
        "files for Nav2's controller_server and local costmap, controllers.yaml and index.yaml.",
    )
    p.add_argument("model", help="model file (appld tune -o model.json)")
    p.add_argument(
        "--format", default="rosparam", help=f"export format: {', '.join(EXPORT_FORMATS)} (default rosparam)"
    )
    p.add_argument("-o", "--output", metavar="DIR", required=True, help="directory to write (created)")
    p.add_argument(
        "--inflation-layer",
        action="append",
        default=None,
        metavar="NAME",
        help="costmap InflationLayer plugin name(s) to write inflation_radius under "
        "(repeatable; default: inflation_layer and inflater_layer; nav2: one, default inflation_layer)",
    )
    p.add_argument("--force", action="store_true", help="export a model tuned on a flat loss")
    p.set_defaults(func=_cmd_export)


def _cmd_export(args) -> int:
    if args.format not in EXPORT_FORMATS:
        raise CliError(f"unknown export format {args.format!r} (known: {', '.join(EXPORT_FORMATS)})")
    if not Path(args.model).is_file():
        raise CliError(f"model file {args.model!r} does not exist")
    import json

    from appld.io.rosparam import DEFAULT_INFLATION_LAYERS, export_rosparam

    with open(args.model, encoding="utf-8") as f:
        try:
            flat = bool((json.load(f).get("report") or {}).get("flat_loss"))
        except (ValueError, AttributeError):
            flat = False  # the exporter's own parser names what is wrong with the file
    if flat and not args.force:
        raise CliError(
            f"{args.model!r} was tuned on a loss that did not change with θ: its parameters mean "
            "nothing (give --force to export them anyway)"
        )
    if args.format == "nav2":
        return _export_nav2(args)
    index = export_rosparam(
        args.model, args.output, inflation_layers=tuple(args.inflation_layer or DEFAULT_INFLATION_LAYERS)
    )
    out = Path(args.output)
    print(f"model      {args.model} ({index['planner']}, sha256 {index['model']['sha256'][:16]})")
    for c in index["contexts"]:
        print(f"  {c['name']:<14s} {out / c['file']}  (loss {c['loss']:.4f})")
    print(f"  {'default':<14s} {out / index['default']['file']}")
    print(f"  {'no context':<14s} {out / index['no_context']['file']}")
    print(f"index      {out / 'index.yaml'}  (mode filter window {index['window']} scans)")
    print(f"load with  rosparam load FILE {index['node']}")
    return EXIT_OK


def _export_nav2(args) -> int:
    from appld.io.nav2 import INFLATION_LAYER, export_nav2

    layers = args.inflation_layer or [INFLATION_LAYER]
    if len(layers) != 1:
        raise CliError("--format nav2 takes one --inflation-layer (the local costmap's plugin name)")
    index = export_nav2(args.model, args.output, layer=layers[0])
    out = Path(args.output)
    print(f"model      {args.model} (dwb, sha256 {index['model']['sha256'][:16]})")
    for c in index["contexts"]:
        print(f"  {c['name']:<14s} {out / c['file']}  (loss {c['loss']:.4f})")
    print(f"  {'default':<14s} {out / index['default']['file']}")
    print(f"  {'no context':<14s} {out / index['no_context']['file']}")
    print(f"  {'controllers':<14s} {out / index['controllers_file']}  (one plugin per context)")
    print(f"index      {out / 'index.yaml'}  (mode filter window {index['window']} scans)")
    print("load with  controller_server --ros-args --params-file FILE")
    return EXIT_OK


def _add_evaluate(subparsers) -> None:
    p = subparsers.add_parser(
        "evaluate",
        help="closed-loop evaluation (the paper's Table III)",
        description="Drive DEFAULT, the model's no-context parameters and APPLD "
        "(online switching) through every region of a world and the whole course.",
    )
    p.add_argument("model", help="model file from appld tune")
    p.add_argument("--world", default="jackal_maze")
    p.add_argument("--world-seed", type=int, default=0)
    p.add_argument("--demo", help="the demonstration (adds BC losses and the demonstrator's times)")
    p.add_argument("--trials", type=int, default=10)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--workers", type=int, default=None)
    p.add_argument("-o", "--output", default=None, help="folder for evaluation.json / .csv")
    p.set_defaults(func=_cmd_evaluate)


def _cmd_evaluate(args) -> int:
    from appld.demonstration import Demonstration
    from appld.model import load_model
    from appld.paper.evaluate import evaluate

    model = load_model(args.model)
    demo = Demonstration.load(args.demo) if args.demo else None
    ev = evaluate(
        _world(args.world, args.world_seed),
        ["DEFAULT", "NO CONTEXT", "APPLD"],
        model=model,
        model_path=args.model,
        demo=demo,
        trials=args.trials,
        seed=args.seed,
        workers=args.workers,
    )
    print(ev.table())
    if args.output:
        for path in ev.write(args.output):
            print(f"wrote {path}")
    return EXIT_OK


def _add_plot(subparsers) -> None:
    p = subparsers.add_parser(
        "plot",
        help="figures: Fig. 3 profiles, loss bars, convergence, top view",
        description="Write the paper's Fig. 3 for this project (laser heat map with "
        "changepoints; v and ω of the demonstration, DEFAULT, no context and APPLD), "
        "per-context loss bars, the optimiser's convergence (loss against evaluations) "
        "and, with --world, a top view of the world.",
    )
    p.add_argument("demo")
    p.add_argument("model")
    p.add_argument("-o", "--output", default="figures")
    p.add_argument("--world", default=None, help="world for the top view (e.g. jackal_maze)")
    p.add_argument("--world-seed", type=int, default=0)
    p.set_defaults(func=_cmd_plot)


def _cmd_plot(args) -> int:
    from appld.demonstration import Demonstration
    from appld.model import load_model
    from appld.paper.plots import plot_convergence, plot_loss_bars, plot_profiles, plot_top_view

    demo, model = Demonstration.load(args.demo), load_model(args.model)
    out = Path(args.output)
    paths = [plot_profiles(demo, model, out / "profiles.png"), plot_loss_bars(model, out / "loss_bars.png")]
    if model.report.get("convergence"):
        paths.append(plot_convergence(model, out / "convergence.png"))
    if args.world:
        paths.append(
            plot_top_view(_world(args.world, args.world_seed), out / "top_view.png", demo=demo, model=model)
        )
    for path in paths:
        print(f"wrote {path}")
    return EXIT_OK


def _add_reproduce(subparsers) -> None:
    p = subparsers.add_parser(
        "reproduce",
        aliases=["demo"],
        help="reproduce the paper: both experiments end to end (the main job)",
        description="Simulate the jackal_maze human demonstration, tune the DWA, "
        "evaluate DEFAULT / no context / APPLD / demonstrator in closed loop, print "
        "Tables II and III; then the bwi_hallway e-band experiment (Table IV). "
        "Writes tables, figures and models to the output folder.",
    )
    p.add_argument("-o", "--output", default="appld-output")
    p.add_argument("--trials", type=int, default=10)
    p.add_argument("--max-evals", type=int, default=200, help="CMA-ES evaluations per context")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--workers", type=int, default=None)
    p.add_argument(
        "--planner",
        choices=("dwa", "dwb"),
        default="dwa",
        help="the maze experiment's planner: dwa (the paper's, default) or dwb (Nav2's DWB)",
    )
    _add_validate_flags(p)
    p.set_defaults(func=_cmd_reproduce)


def _cmd_reproduce(args) -> int:
    from appld.paper.experiment import run_experiment

    run_experiment(
        args.output,
        trials=args.trials,
        max_evals=args.max_evals,
        seed=args.seed,
        workers=args.workers,
        validate=_validation(args),
        maze_planner=args.planner,
    )
    return EXIT_OK


def _add_benchmark(subparsers) -> None:
    p = subparsers.add_parser(
        "benchmark",
        help="benchmarks: the BARN worlds with the BARN Challenge's protocol",
        description="Run a benchmark and write DIR/summary.json and DIR/worlds.csv.",
    )
    which = p.add_subparsers(dest="benchmark", required=True, metavar="BENCHMARK")
    b = which.add_parser(
        "barn",
        help="BARN: start (-2.25, 3), goal 10 m ahead, 1 m radius, 100 s, no stuck detection",
        description="The BARN benchmark with the BARN Challenge's run.py protocol: success "
        "within 1 m of the goal, collision of the robot's body, timeout 100 s after the robot "
        "first moved 0.1 m; move_base plans on a global costmap sensed from the scans.",
    )
    b.add_argument("--barn-path", required=True, help="the barn.npz data file")
    b.add_argument("--worlds", default="test", help="test (0, 6, ..., 294), all, or a list like 0,6,12")
    b.add_argument("--trials", type=int, default=10, help="seeds per world")
    b.add_argument(
        "--params",
        default="default",
        help="default, a tuned model (.json, run by the adaptive planner) or a parameter file (.yaml)",
    )
    b.add_argument("--planner", choices=("dwa", "eband", "dwb"), default="dwa")
    b.add_argument("--workers", type=int, default=None)
    b.add_argument("-o", "--output", required=True)
    b.set_defaults(func=_cmd_benchmark)


def _cmd_benchmark(args) -> int:
    from appld.paper import barn

    worlds = barn.parse_worlds(args.worlds)
    if not Path(args.barn_path).is_file():
        raise CliError(f"BARN data {args.barn_path!r} does not exist")
    params, model_path = None, None
    if args.params.endswith(".json"):
        if not Path(args.params).is_file():
            raise CliError(f"model {args.params!r} does not exist")
        model_path = args.params
    elif args.params != "default":
        params = _flat_params(_load_yaml_mapping(args.params), args.planner, args.params)
    summary, paths = barn.benchmark(
        args.barn_path, worlds, args.trials, args.planner, params, model_path, args.workers, args.output
    )
    print(barn.table(summary))
    print(f"{summary['runs']} runs in {summary['wall_time_s']:.1f} s on {summary['workers']} workers")
    for path in paths:
        print(f"wrote {path}")
    return EXIT_OK


SUBCOMMANDS = [
    _add_simulate,
    _add_benchmark,
    _add_import_bag,
    _add_tune,
    _add_map,
    _add_export,
    _add_evaluate,
    _add_plot,
    _add_reproduce,
]
"""Functions that add one subparser each, in --help order."""


def build_parser() -> argparse.ArgumentParser:
    from appld import __version__

    parser = argparse.ArgumentParser(
        prog="appld", description="APPLD: learn navigation-planner parameters from a demonstration."
    )
    parser.add_argument("--version", action="version", version=f"appld {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    subparsers.required = True
    for add in SUBCOMMANDS:
        add(subparsers)
    return parser


def main(argv=None) -> int:
    """Runs the command line; returns the exit code (the console script exits with it)."""
    from appld.sim import DemonstrationFailed

    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:  # argparse has printed its usage message
        return int(e.code) if isinstance(e.code, int) else EXIT_USAGE
    try:
        return int(args.func(args))
    except DemonstrationFailed as e:
        print(f"appld: error: {e}", file=sys.stderr)
        return EXIT_FAILED
    except (ValueError, TypeError, ImportError) as e:
        print(f"appld: error: {e}", file=sys.stderr)
        return EXIT_USAGE
    except OSError as e:
        print(
            f"appld: error: {e.strerror or e}"
            + (f": {e.filename!r}" if getattr(e, "filename", None) else ""),
            file=sys.stderr,
        )
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("appld: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
