"""The whole loop from Python: the default Agent and the MissionRunner with Python antenna, base, camera and clock,
against the C++ loop on the same seeds (golden "missions"); Python exceptions carried back unchanged; MemoryMerge."""
import itertools
import threading

import numpy as np
import pytest

import feeler
from feeler import sim


class Antenna:
    """A Python antenna driver over the simulated one, counting its moves."""

    def __init__(self, inner):
        self.inner, self.moves = inner, 0

    def move_to(self, target):
        self.moves += 1
        return self.inner.move_to(target)


class Base:
    """A Python base over the simulated one; answers with a tuple, as a user's may."""

    def __init__(self, inner):
        self.inner, self.stops = inner, 0

    def drive(self, distance_m):
        m = self.inner.drive(distance_m)
        return (m.commanded_m, m.measured_m)

    def stop(self):
        self.stops += 1
        self.inner.stop()


class Camera:
    def __init__(self, inner):
        self.inner = inner

    def capture(self):
        return self.inner.capture()


def step_clock():
    """One second per reading: the golden program's clock."""
    t = itertools.count(1)
    return lambda: float(next(t))


def small_camera(golden):
    w, h, fx, fy, cx, cy = golden["missions"]["camera"]
    return sim.DepthCamera(width_px=int(w), height_px=int(h), fx_px=fx, fy_px=fy, cx_px=cx, cy_px=cy)


def sim_agent(threads=1, **kw):
    settings = sim.agent_settings()
    settings.threads = threads
    return feeler.Agent(settings, planner=sim.haptic_planner(), **kw)


# Two threads run the frame pass, the descriptor and the planner in parallel: the missions stay the same.
@pytest.mark.parametrize("threads", [1, 2])
def test_missions_equal_the_cpp_loop_on_the_same_seeds(golden, threads):
    g = golden["missions"]
    camera = small_camera(golden)
    agent = sim_agent(threads)
    runner = feeler.MissionRunner(feeler.MissionSettings(goal_m=g["goal_m"]), clock=step_clock())
    outcomes = set()
    for expected in g["runs"]:
        scene = sim.make_scene(sim.ObjectKind(expected["kind"]), expected["seed"], sim.Backdrop(expected["backdrop"]))
        rig = sim.MissionRig(scene, camera, expected["seed"])
        antenna, base = Antenna(rig.antenna), Base(rig.base)
        r = runner.run(agent, base, Camera(rig.camera), antenna)
        assert int(r.outcome) == expected["outcome"]
        assert (r.steps, r.assessments, r.probe_moves) == (
            expected["steps"],
            expected["assessments"],
            expected["probe_moves"],
        )
        assert [int(e.kind) for e in r.trace] == expected["event_kinds"]
        assert [int(e.action) for e in r.trace] == expected["actions"]
        assert [int(e.label) for e in r.trace] == expected["labels"]
        assert [e.probe_moves for e in r.trace] == expected["event_probe_moves"]
        np.testing.assert_allclose([e.measured_m for e in r.trace], expected["event_measured_m"], rtol=0, atol=1e-12)
        np.testing.assert_allclose(
            [e.traverse.difference for e in r.trace], expected["gist_differences"], rtol=0, atol=1e-12
        )
        assert antenna.moves == r.probe_moves  # every move went through the Python driver
        assert base.stops >= 1  # the runner stops the base when the mission ends
        outcomes.add(r.outcome)
    assert agent.memory_size == g["memory_size"]
    # The seeds cover more than one ending (a test that cannot fail on them would be no test).
    assert {feeler.MissionOutcome.Completed, feeler.MissionOutcome.TurnedBack, feeler.MissionOutcome.Stuck} <= outcomes


def first_frame(kind=sim.ObjectKind.Shrub, seed=3):
    scene = sim.make_scene(kind, seed)
    return scene, sim.DepthCamera().render(scene, seed)


class Boom(Exception):
    pass


class RaisingAntenna:
    def __init__(self, after=0):
        self.after, self.calls = after, 0

    def move_to(self, target):
        self.calls += 1
        if self.calls > self.after:
            raise Boom("the servo bus is down")
        return feeler.MoveResult.reached()


def test_an_exception_in_move_to_surfaces_unchanged_from_assess():
    _, frame = first_frame()
    agent = sim_agent()
    antenna = RaisingAntenna(after=2)
    with pytest.raises(Boom, match="the servo bus is down") as info:
        agent.assess(frame, antenna)
    assert type(info.value) is Boom and antenna.calls == 3
    # The agent is usable afterwards: the same frame probed with a working driver gives a decision.
    d = agent.assess(frame, Antenna(sim.MissionRig(first_frame()[0], sim.DepthCamera(), 1).antenna))
    assert d.action == feeler.Action.Probed and d.label != feeler.Label.Unknown


def test_an_exception_in_any_mission_callback_stops_the_base_and_surfaces_unchanged(golden):
    scene = sim.make_scene(sim.ObjectKind.ShrubPatch, 1)
    rig = sim.MissionRig(scene, small_camera(golden), 1)

    class FailingBase(Base):
        def drive(self, distance_m):
            raise Boom("wheel encoder lost")

    class FailingCamera:
        def capture(self):
            raise Boom("camera unplugged")

    runner = feeler.MissionRunner(clock=step_clock())
    for base, camera, antenna, message in [
        (Base(rig.base), Camera(rig.camera), RaisingAntenna(), "servo bus"),
        (FailingBase(rig.base), Camera(rig.camera), Antenna(rig.antenna), "wheel encoder"),
        (Base(rig.base), FailingCamera(), Antenna(rig.antenna), "camera unplugged"),
    ]:
        with pytest.raises(Boom, match=message):
            runner.run(sim_agent(), base, camera, antenna)
        assert base.stops == 1


def test_a_clock_that_raises_surfaces_unchanged(golden):
    scene = sim.make_scene(sim.ObjectKind.ShrubPatch, 1)
    rig = sim.MissionRig(scene, small_camera(golden), 1)

    def clock():
        raise Boom("no time")

    with pytest.raises(Boom, match="no time"):
        feeler.MissionRunner(clock=clock).run(sim_agent(), Base(rig.base), Camera(rig.camera), Antenna(rig.antenna))


def test_callbacks_that_answer_the_wrong_thing_are_named():
    _, frame = first_frame()

    class Silent:
        def move_to(self, target):
            return None

    with pytest.raises(TypeError, match="move_to must return a feeler.MoveResult.*NoneType"):
        sim_agent().assess(frame, Silent())
    with pytest.raises(ValueError, match="Agent.assess: takes float32"):
        sim_agent().assess(frame.astype(np.float64), Silent())
    with pytest.raises(ValueError, match="looks transposed"):
        sim_agent().assess(np.ascontiguousarray(frame.T), Silent())

    class DoubleCamera:
        def capture(self):
            return frame.astype(np.float64)

    with pytest.raises(ValueError, match="capture\\(\\): takes float32"):
        feeler.MissionRunner().run(sim_agent(), Base(None), DoubleCamera(), Silent())

    class WordyBase:
        def drive(self, distance_m):
            return "forward"

        def stop(self):
            pass

    rig = sim.MissionRig(sim.make_scene(sim.ObjectKind.ShrubPatch, 1), sim.DepthCamera(), 1)
    with pytest.raises(TypeError, match="BaseMotion or a \\(commanded_m, measured_m\\) tuple, got a str"):
        feeler.MissionRunner().run(sim_agent(), WordyBase(), Camera(rig.camera), Antenna(rig.antenna))


def test_a_callback_calling_its_own_agent_raises_instead_of_deadlocking():
    _, frame = first_frame()
    agent = sim_agent()

    class Reentrant:
        def move_to(self, target):
            agent.stuck()
            return feeler.MoveResult.reached()

    with pytest.raises(RuntimeError, match="from inside the agent's own call"):
        agent.assess(frame, Reentrant())


def test_two_threads_take_turns_on_one_agent():
    """The second thread waits for the agent's lock without the GIL, so the first one's move_to (which needs the
    GIL) runs: were the GIL kept while waiting, this would deadlock (the join's timeout then fails the test)."""
    scene, frame = first_frame()
    agent = sim_agent()
    results, errors = [], []
    started = threading.Event()

    class Slow:
        def __init__(self):
            self.inner = sim.MissionRig(scene, sim.DepthCamera(), 1).antenna

        def move_to(self, target):
            started.set()
            return self.inner.move_to(target)

    def assess():
        try:
            results.append(agent.assess(frame, Slow()))
        except Exception as e:  # noqa: BLE001 - reported below
            errors.append(e)

    threads = [threading.Thread(target=assess) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(60)
    assert not errors and len(results) == 2
    assert started.is_set()
    assert agent.memory_size >= 1


def test_a_journal_agent_keeps_what_it_learned(tmp_path):
    scene, frame = first_frame()
    path = str(tmp_path / "robot.journal")
    with sim_agent(journal=path, origin="robot-a") as agent:
        assert agent.persistent
        d = agent.assess(frame, Antenna(sim.MissionRig(scene, sim.DepthCamera(), 1).antenna))
        assert d.action == feeler.Action.Probed and d.learned is not None
    assert agent.closed
    with pytest.raises(ValueError, match="Agent.assess: the agent is closed"):
        agent.assess(frame, RaisingAntenna())
    again = sim_agent(journal=path, origin="robot-a")  # the journal's writer lock was released by close()
    assert again.memory_size == 1
    r = again.recall(d.descriptor)
    assert r.label == d.label and r.neighbors[0].distance == 0
    again.close()
    assert not sim_agent().persistent


def test_memory_merge_joins_two_robots_journals(tmp_path):
    layout = feeler.RecommendedDescriptor().layout
    rng = np.random.default_rng(5)
    values = rng.random((6, layout.dimension), dtype=np.float32)
    paths = []
    for robot, rows in (("a", values[:4]), ("b", values[4:])):
        paths.append(str(tmp_path / (robot + ".journal")))
        with feeler.PersistentMemory.open(paths[-1], layout, origin=robot, fsync="never") as pm:
            for i, v in enumerate(rows):
                pm.add(v, feeler.Label(i % 2))
            if robot == "a":
                pm.relabel(1, feeler.Label.NotTraversable)
    merge = feeler.MemoryMerge()
    for p in paths + paths[:1]:  # the same journal twice is one set of records
        assert merge.add_journal(p).adds >= 2
    assert len(merge) == 6 and merge.live == 6
    by_identity = {(r.origin, r.origin_id): r for r in merge.records}
    assert by_identity[("a", 1)].label == feeler.Label.NotTraversable  # the later relabel wins
    np.testing.assert_array_equal(by_identity[("b", 2)].descriptor, values[5])
    out = str(tmp_path / "merged.journal")
    assert merge.write_journal(out, "fleet").records == 6
    with feeler.PersistentMemory.open(out, layout, origin="fleet") as pm:
        assert len(pm) == 6
    again = feeler.MemoryMerge()
    again.add_journal(out)
    assert len(again) == 6
    with pytest.raises(ValueError, match="on_conflict must be"):
        feeler.MemoryMerge("newest")


def test_settings_take_their_fields_by_name_and_refuse_unknown_ones():
    s = feeler.AgentSettings(reach_m=0.8, estimate_ground=True)
    assert s.reach_m == pytest.approx(0.8) and s.estimate_ground
    assert feeler.AgentSettings().reach_m == pytest.approx(1.0)  # the C++ default
    assert feeler.MissionSettings(goal_m=2.0).goal_m == 2.0
    with pytest.raises(ValueError, match="AgentSettings: no setting 'reach'"):
        feeler.AgentSettings(reach=0.8)
    with pytest.raises(ValueError, match="MissionSettings: no setting 'goal'"):
        feeler.MissionSettings(goal=2.0)
    with pytest.raises(TypeError):
        feeler.AgentSettings(reach_m="far")
    assert feeler.AgentSettings().threads == 1 and feeler.AgentSettings(threads=2).threads == 2
    with pytest.raises(ValueError, match="execution"):
        feeler.Agent(feeler.AgentSettings(threads=0))
