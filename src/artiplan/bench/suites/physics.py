"""``artiplan bench physics``: the physics backend's measured figures (docs/explanation/physics.md).

Three parts, each a table:

* **reach** — for each arm model in its default layout, the fraction of the robot loop's
  tasks (:func:`~artiplan.robot.tasks.lying_task`, seeds 1…N, δ = 90°) for which every
  step of the exact solver's optimal plan has an arm pair with IK solutions and a
  collision-free motion (the backend's own ``reach``, the object laid as for a run);
* **perception** — tag orientation error (median, 95th percentile) and detection rate of
  the overhead camera on random poses, with the arms hidden, retreated, and down on their
  grasp points (occlusion during grasps); with ``--perception depth``, the chain fitted to
  the depth camera's image beside the tags on the same poses, for the paper's objects and
  a chain of 20 short links, at each ``--depth-noise`` scale
  (:mod:`artiplan.bench.depth_figures`);
* **loop** — ``N`` runs of the loop per model at perception σ 0: success, how many runs
  planned around refused steps (reach-aware replanning), the agreement of each executed
  step's discretised result with the PDDL effect the validator's simulator predicts, the
  tags found in the loop's own looks (taken after the arms retreat), simulated and wall
  time per action, peak memory of this process.
"""

from __future__ import annotations

import math
import random
import resource
import statistics
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, TextIO

from artiplan import values
from artiplan.bench.options import name_list, option

if TYPE_CHECKING:
    from artiplan.robot.scene import Preset

PARTS = ("reach", "perception", "loop", "rope")


def scale_list(text: str) -> tuple[float, ...]:
    """``1,2,4`` → (1.0, 2.0, 4.0), each finite and ≥ 0."""
    scales = tuple(values.nonnegative(part) for part in text.split(",") if part.strip())
    if not scales:
        raise ValueError("expected at least one noise scale")
    return scales


@dataclass(frozen=True, slots=True)
class PhysicsOptions:
    """The options of ``bench physics``."""

    parts: tuple[str, ...] = option(PARTS[:3], "comma-separated parts: reach,perception,loop "
                                    "(default), rope (hours: docs/rope.md)", parse=name_list)
    presets: tuple[str, ...] = option(("seven-stiff", "three-loose"), "comma-separated presets",
                                      parse=name_list)
    tasks: int = option(100, "tasks per preset for reach", parse=values.count)
    trials: int = option(20, "runs per preset and model for loop", parse=values.count)
    models: tuple[str, ...] = option(("conditional", "basic"), "loop: models",
                                     parse=name_list)
    first_seed: int = option(1, "seed of the first loop run (seeds first … first + trials − 1)",
                             parse=values.count)
    poses: int = option(20, "random poses for perception", parse=values.count)
    arms: tuple[str, ...] = option((), "arm models for reach (default: all)", parse=name_list)
    perception: str = option("tags", "perception and loop: tags, or depth (the chain fitted "
                             "to the depth camera's image)", choices=("tags", "depth"))
    objects: tuple[str, ...] = option((), "depth perception's objects (default all: "
                                      "three-loose, seven-stiff, twenty)", parse=name_list)
    depth_noise: tuple[float, ...] = option((1.0,), "depth sensor noise scales, comma-"
                                            "separated (loop: a row per scale)",
                                            parse=scale_list)
    rope_links: tuple[str, ...] = option(("5", "10", "20"), "rope: abstraction sizes k",
                                         parse=name_list)
    rope_models: tuple[str, ...] = option(("basic", "conditional"), "rope: models",
                                          parse=name_list)
    rope_shapes: tuple[str, ...] = option(("u", "s", "l", "arc", "circle"),
                                          "rope: named goal shapes", parse=name_list)
    rope_random: int = option(20, "rope: random goals (hidden seeds), 0 or more",
                              parse=lambda text: values.whole(text, 0))


def _reach_row(arm: str, preset: Preset, tasks: int) -> list[str]:
    from artiplan.exact import chain_plan, instance_chain
    from artiplan.formulations import Model, Variant, formulation
    from artiplan.instances import Instance
    from artiplan.model import Grid
    from artiplan.robot.backend import BackendSetup
    from artiplan.robot.dispatch import Manipulation
    from artiplan.robot.laying import chain_pose
    from artiplan.robot.physical import PhysicalWorld
    from artiplan.robot.tasks import lying_task

    grid, model = Grid(90), Model.CONDITIONAL
    backend = PhysicalWorld(BackendSetup(preset, record_frames=False), random.Random(0), arm)
    obj, made, reached = backend.obj, formulation(model), 0
    for seed in range(1, tasks + 1):
        initial, goal = lying_task(obj, grid, random.Random(seed))
        backend.reset(initial, goal)
        pose, every = backend.pose, True
        instance = Instance("reach", obj, grid, initial, goal, model, Variant.EXACT)
        for step in chain_plan(instance_chain(instance)):
            r = made.physical_rotation(obj, step)
            degrees = float(r.direction * grid.step)
            if backend.reach(Manipulation.of(r), pose, ("left", "right"), degrees) is None:
                every = False
                break
            pose = pose.turned(obj, r.joint, r.side, degrees)
            backend.world.place(chain_pose(pose))
        reached += every
    backend.close()
    mounts = "; ".join(
        f"{m.name} ({m.x:g}, {m.y:g}, {m.z:g}) yaw {m.yaw_deg:g}°" for m in backend.world.mounts
    )
    return [arm, mounts, preset.name, f"{reached}/{tasks}", f"{100 * reached / tasks:.0f} %"]


def _perception_rows(poses: int) -> list[list[str]]:
    from artiplan.model import ArticulatedObject
    from artiplan.physics.camera import Cameras
    from artiplan.physics.scene import JointCharacter
    from artiplan.physics.world import ChainPose, PhysicsWorld

    obj = ArticulatedObject.uniform(7, 0.2)
    world = PhysicsWorld(obj, JointCharacter.STIFF)
    cameras = Cameras(world.model, {"overhead": world.config.camera_pixels})
    rng = random.Random(7)
    tag_height = world.config.link_thickness + 0.001
    results: dict[str, tuple[list[float], list[int]]] = {
        k: ([], []) for k in ("arms hidden", "arms retreated", "hands on their grasps")
    }
    for _ in range(poses):
        first = rng.uniform(0.0, 360.0)
        truth = [first]
        for _ in range(obj.joints - 1):
            truth.append(truth[-1] + rng.choice((-90.0, 0.0, 0.0, 90.0)) + rng.uniform(-20, 20))
        pose = ChainPose((rng.uniform(-0.5, 0.1), rng.uniform(-0.3, 0.3)), tuple(truth))
        world.place(pose)
        plan = _some_grasp(world, rng.randrange(2, obj.joints + 1))
        for case, arms in results.items():
            if case == "hands on their grasps":
                if plan is None:
                    continue
                for arm, q in plan.at.items():
                    world.set_arm(arm, q, qpos=True)
                world.step(1)
            image = cameras.render(world.data, "overhead", arms=case != "arms hidden")
            seen = cameras.observe(world.data, image, tag_height)
            arms[1].append(len({o.link for o in seen if o.link <= obj.joints}))
            arms[0].extend(
                _angle_error(o.orientation_deg, truth[o.link - 1])
                for o in seen
                if o.link <= obj.joints
            )
        world.place(pose)
    cameras.close()
    rows = []
    for case, (errors, counts) in results.items():
        errors.sort()
        p95 = errors[min(len(errors) - 1, math.ceil(0.95 * len(errors)) - 1)] if errors else 0
        rate = sum(counts) / (len(counts) * obj.joints) if counts else 0.0
        median = statistics.median(errors) if errors else 0.0
        detected = f"{100 * rate:.1f} %"
        rows.append([case, str(len(counts)), f"{median:.2f}°", f"{p95:.2f}°", detected])
    return rows


def _some_grasp(world: Any, joint: int) -> Any:
    """A collision-free motion plan turning ``joint`` (any arm pair, any grasp spots), or
    ``None``."""
    from artiplan.model import Side
    from artiplan.physics.manipulation import SPOT_CHOICES, manipulation_for
    from artiplan.physics.motion import MotionPlan, plan_motion

    for spots in SPOT_CHOICES:
        for turn, hold in (("right", "left"), ("left", "right")):
            rotation = (joint, Side.DOWNSTREAM, 90.0)
            m = manipulation_for(world.obj, world.pose(), rotation, turn, hold, spots=spots)
            plan = plan_motion(world, m)
            if isinstance(plan, MotionPlan):
                return plan
    return None


def _angle_error(a: float, b: float) -> float:
    d = (a - b) % 360.0
    return min(d, 360.0 - d)


def _models(names: tuple[str, ...]) -> list[Any]:
    """The loop's models by name (``--models basic,conditional``)."""
    from artiplan.errors import InputError
    from artiplan.formulations import Model

    known = {m.value: m for m in Model}
    unknown = [n for n in names if n not in known]
    if unknown or not names:
        raise InputError(f"--models: {', '.join(unknown) or 'none'} (known: {', '.join(known)})")
    return [known[n] for n in names]


def _loop_rows(
    preset: Preset, options: PhysicsOptions, depth_noise: float, log: TextIO
) -> list[list[str]]:
    from artiplan.engines import registry
    from artiplan.robot.backend import Faults, PerceptionMode
    from artiplan.robot.events import ActionEvent, BlockedEvent, PerceiveEvent
    from artiplan.robot.loop import RunConfig, run_loop

    trials, first, perception = options.trials, options.first_seed, options.perception
    rows = []
    for model in _models(options.models):
        successes, matches, actions, around = 0, 0, 0, 0
        errors: list[float] = []
        simulated: list[float] = []
        wall: list[float] = []
        tags = [0, 0]  # tags found in the loop's looks, tags there were
        for seed in range(first, first + trials):
            config = RunConfig(
                preset, model=model, noise_deg=0.0, seed=seed, faults=Faults(slip=0.05),
                backend="physics",
                record_frames=False,
                perception=PerceptionMode(perception),
                depth_noise=depth_noise,
            )
            result = run_loop(config, registry.create("exact"))
            successes += result.success
            errors.append(result.final_error_deg)
            log.write(f"  {preset.name} {model.value} seed {seed}: {result.success} "
                      f"({result.reason or 'goal'}; error {result.final_error_deg:.1f}°)\n")
            around += any(isinstance(e, BlockedEvent) and e.excluded for e in result.events)
            for event in result.events:
                if isinstance(event, ActionEvent | PerceiveEvent):
                    # The last look of each perception, taken with the arms retreated.
                    tags[0] += len({s.link for s in event.percept.sightings})
                    tags[1] += result.obj.joints
                if isinstance(event, ActionEvent):
                    actions += 1
                    matches += event.match
                    details: Any = event.execution.details
                    simulated.append(float(details.get("simulated_seconds", 0.0)))
                    wall.append(float(details.get("wall_seconds", 0.0)))
        sensing = "tags" if perception == "tags" else f"depth × {depth_noise:g}"
        rows.append([
            preset.name, model.value, sensing, f"{successes}/{trials}",
            f"{100 * successes / trials:.0f} %", f"{statistics.median(errors):.1f}°",
            str(around),
            f"{matches}/{actions}", f"{100 * matches / max(1, actions):.0f} %",
            f"{100 * tags[0] / max(1, tags[1]):.1f} %" if perception == "tags" else "-",
            f"{statistics.median(simulated):.1f} s" if simulated else "-",
            f"{statistics.median(wall):.1f} s" if wall else "-",
        ])
    return rows


def _table(header: list[str], rows: list[list[str]]) -> list[str]:
    lines = ["| " + " | ".join(header) + " |", "|" + " --- |" * len(header)]
    return lines + ["| " + " | ".join(row) + " |" for row in rows] + [""]


def run(options: PhysicsOptions, log: TextIO) -> str:
    """Run the chosen parts; returns the Markdown report."""
    from artiplan.errors import InputError

    _models(options.models)  # refused before anything runs
    from artiplan.physics.arms import ARM_MODELS
    from artiplan.robot.scene import preset

    unknown = [p for p in options.parts if p not in PARTS]
    if unknown:
        raise InputError(f"--parts: unknown part {unknown[0]!r} (known: {', '.join(PARTS)})")
    presets = [preset(name) for name in options.presets]
    out = ["# Physics backend figures", ""]
    if "reach" in options.parts:
        rows = []
        for arm in options.arms or tuple(ARM_MODELS):
            for chosen in presets:
                log.write(f"reach: {arm}, {chosen.name}\n")
                rows.append(_reach_row(arm, chosen, options.tasks))
        out += ["## Reach (conditional model, optimal plans, δ = 90°)", ""]
        out += _table(["arm", "mounts (m)", "preset", "tasks reached", "rate"], rows)
    if "perception" in options.parts and options.perception == "depth":
        from artiplan.bench.depth_figures import PERCEPTION_HEADER, SAMPLES, perception_rows

        chosen_samples = [s for s in SAMPLES if not options.objects or s.key in options.objects]
        if not chosen_samples:
            known = ", ".join(s.key for s in SAMPLES)
            raise InputError(f"--objects: none of {', '.join(options.objects)} (known: {known})")
        for scale in options.depth_noise:
            out += [f"## Depth perception (RealSense D435 model × {scale:g}, arms at home; "
                    "tags on the same poses)", ""]
            rows = perception_rows(options.poses, scale, log, chosen_samples)
            out += _table(PERCEPTION_HEADER, rows)
    elif "perception" in options.parts:
        log.write("perception\n")
        out += ["## Perception (7 links of 20 cm, overhead camera, arms as stated)", ""]
        header = ["arms", "poses", "median error", "p95 error", "tags detected"]
        out += _table(header, _perception_rows(options.poses))
    if "loop" in options.parts:
        rows = []
        for chosen in presets:
            log.write(f"loop: {chosen.name}\n")
            for scale in options.depth_noise if options.perception == "depth" else (1.0,):
                rows += _loop_rows(chosen, options, scale, log)
        peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
        seeds = f"seeds {options.first_seed}–{options.first_seed + options.trials - 1}"
        out += [f"## Loop (σ 0, slip 0.05 as `artiplan run`, exact planner, {seeds})", ""]
        header = ["preset", "model", "perception", "success", "rate", "median final error",
                  "runs planned around",
                  "steps as predicted", "agreement", "tags seen when the loop looks",
                  "simulated s/action", "wall s/action"]
        out += _table(header, rows)
        out += [f"Peak memory of this process: {peak:.0f} MB.", ""]
    if "rope" in options.parts:
        from artiplan.bench.suites.physics_rope import ROPE_HEADER, goal_list, rope_rows

        links = [int(values.count(k)) for k in options.rope_links]
        goals = goal_list(options.rope_shapes, options.rope_random)
        out += [f"## Rope (a 1 m cable, {len(goals)} goals, exact planner, δ = 15°)", ""]
        out += _table(ROPE_HEADER, rope_rows(links, options.rope_models, goals, log))
    return "\n".join(out)
