"""``robot-nav live`` against NAOqi services on a real ``qi`` session on 127.0.0.1
(tests/robot/fake_nao.py): a whole episode reaches the goal, and every way out of the run
(the goal, a motion error, a fall, a silent or hung camera, Ctrl-C) leaves the robot
stopped and resting, its camera released."""

from __future__ import annotations

import json
import math
import signal
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

pytest.importorskip("qi", reason="the nao extra (the qi SDK) is not installed")

from robot.cli import main
from robot.core.scenario import load_scenario
from robot.sim.walk import relative

from .fake_nao import ROOT, FakeNao

FIG06 = load_scenario(ROOT / "robot" / "scenarios" / "fig06.yaml")


@pytest.fixture
def nao() -> Iterator[FakeNao]:
    with FakeNao(FIG06) as robot:
        yield robot


def _live(nao: FakeNao, out: Path, *extra: str) -> int:
    gx, gy = relative(FIG06.start, FIG06.goal.x, FIG06.goal.y)
    return main(["live", "--robot", nao.url, "--planner", "fuzzy-mdp", "--goal", f"{gx},{gy}",
                 "--out", str(out), "--max-steps", "40", *extra])


def test_a_whole_episode_reaches_the_goal_and_leaves_the_robot_resting(
        nao: FakeNao, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert _live(nao, tmp_path / "out") == 0
    metrics = json.loads((tmp_path / "out" / "metrics.json").read_text())
    assert metrics["reached"] is True and metrics["stop_reason"] == "reached"
    # the fake's odometry is exact, so the true pose is where the odometry says: at the goal
    assert math.hypot(nao.true.x - FIG06.goal.x, nao.true.y - FIG06.goal.y) <= FIG06.goal.radius
    assert metrics["steps"] == nao.calls.count("moveTo") > 5
    assert not {"oracle_length_m", "spl", "collisions"} & set(metrics)
    assert metrics["robot"] == nao.url and metrics["resolution"] == "160x120"
    assert (tmp_path / "out" / "path.png").stat().st_size > 10_000
    # stand up before the first move; the bottom camera in YUV422 at kQQVGA
    assert nao.calls.index("goToPosture StandInit") < nao.calls.index("moveTo")
    assert nao.calls.index("wakeUp") < nao.calls.index("goToPosture StandInit")
    assert nao.video.subscribed == [(1, 0, 9, 15)]
    assert nao.left_safe()
    assert "reached the goal after" in capsys.readouterr().out


def test_a_live_run_writes_the_video_and_report_as_a_simulated_one(
        nao: FakeNao, tmp_path: Path) -> None:
    from .sim.test_report_html import _steps, codec_and_frames

    assert _live(nao, tmp_path / "out", "--video", "--report") == 0
    metrics = json.loads((tmp_path / "out" / "metrics.json").read_text())
    # one frame per decision
    assert codec_and_frames(tmp_path / "out" / "camera.webm") == ("VP80", metrics["steps"])
    page = (tmp_path / "out" / "report.html").read_text()
    steps = _steps(page)
    assert len(steps) == metrics["steps"]
    # the poses are the odometry's, in the start pose's frame: the walk starts at the origin
    assert steps[0]["before"] == [0.0, 0.0, 0.0]
    gx, gy = metrics["goal"]
    last = steps[-1]["after"]
    assert steps[-1]["distance"] == round(math.hypot(gx - last[0], gy - last[1]), 3)
    assert steps[-1]["distance"] <= metrics["goal_radius"]
    assert all(s["frame"].startswith("data:image/jpeg;") and len(s["reward"]) == 5
               for s in steps)
    assert f"live / fuzzy-mdp: reached after {metrics['steps']} steps" in page
    assert "<rect" not in page.split('id="map"')[1].split("</svg>")[0]  # no room: not known


def test_a_motion_error_stops_the_walk_and_is_one_line(
        nao: FakeNao, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    nao.fail_at = 3
    assert _live(nao, tmp_path / "out") == 1
    err = capsys.readouterr().err
    assert err.splitlines()[-1] == ("robot-nav live: ALMotion.moveTo failed: RuntimeError: "
                                    "ALMotion: the left knee motor is too hot")
    assert nao.calls.count("moveTo") == 3
    assert nao.left_safe()


def test_a_stop_that_fails_after_a_motion_error_says_both(
        nao: FakeNao, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    nao.fail_at, nao.stop_fails = 2, True
    assert _live(nao, tmp_path / "out") == 1
    assert capsys.readouterr().err.splitlines()[-1] == (
        "robot-nav live: ALMotion.moveTo failed: RuntimeError: ALMotion: the left knee motor "
        "is too hot; then stopping the NAO failed, it may still be walking: "
        "ALMotion.stopMove: RuntimeError: ALMotion: the motion proxy is not responding")
    # rest and the camera's release are still tried after stopMove failed
    assert nao.calls[nao.calls.index("stopMove"):] == ["stopMove", "rest", "unsubscribe"]


def test_a_stop_that_fails_after_a_fall_names_the_fall_first(
        nao: FakeNao, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    nao.fall_at, nao.stop_fails = 2, True
    assert _live(nao, tmp_path / "out") == 1
    assert capsys.readouterr().err.splitlines()[-1] == (
        "robot-nav live: the robot fell (ALMemory robotHasFallen); then stopping the NAO "
        "failed, it may still be walking: ALMotion.stopMove: RuntimeError: ALMotion: the "
        "motion proxy is not responding")


def test_a_fall_stops_the_walk_with_a_clear_message(
        nao: FakeNao, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    nao.fall_at = 2
    assert _live(nao, tmp_path / "out") == 1
    assert capsys.readouterr().err.splitlines()[-1] == (
        "robot-nav live: the robot fell (ALMemory robotHasFallen) at step 2; the walk was "
        "stopped and the robot rests")
    metrics = json.loads((tmp_path / "out" / "metrics.json").read_text())
    assert (metrics["stop_reason"], metrics["steps"]) == ("fallen", 1)
    assert nao.calls.count("moveTo") == 2  # no move after the fall
    assert nao.left_safe()


@pytest.mark.parametrize("silent", [False, True], ids=["hung", "no-image"])
def test_no_frame_within_the_timeout_stops_the_walk(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], silent: bool) -> None:
    with FakeNao(FIG06, silent_camera=silent) as nao:
        nao.stall_at = 1 if silent else 4
        assert _live(nao, tmp_path / "out", "--frame-timeout", "0.5") == 1
        moves = nao.calls.count("moveTo")
        assert nao.left_safe()
    assert capsys.readouterr().err.splitlines()[-1] == (
        f"robot-nav live: no camera frame within 0.5 s at step {moves + 1}; the walk was "
        "stopped and the robot rests")
    assert moves == (0 if silent else 3)
    metrics = json.loads((tmp_path / "out" / "metrics.json").read_text())
    assert metrics["stop_reason"] == "frame-timeout"


def test_ctrl_c_stops_the_walk_and_keeps_the_metrics(nao: FakeNao, tmp_path: Path) -> None:
    nao.interrupt_at = 2
    assert _live(nao, tmp_path / "out") == 130
    metrics = json.loads((tmp_path / "out" / "metrics.json").read_text())
    assert metrics["stop_reason"] == "interrupted"
    assert nao.left_safe()


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGHUP])
def test_a_kill_or_a_closed_terminal_stops_the_walk_as_ctrl_c_does(
        nao: FakeNao, tmp_path: Path, signum: signal.Signals) -> None:
    nao.interrupt_at, nao.interrupt_signal = 2, signum
    before = signal.getsignal(signum)
    assert _live(nao, tmp_path / "out") == 130
    metrics = json.loads((tmp_path / "out" / "metrics.json").read_text())
    assert metrics["stop_reason"] == "interrupted"
    assert nao.left_safe()
    assert signal.getsignal(signum) is before  # the run's handler is gone with the run


def test_the_step_limit_stops_the_walk(nao: FakeNao, tmp_path: Path) -> None:
    gx, gy = relative(FIG06.start, FIG06.goal.x, FIG06.goal.y)
    assert main(["live", "--robot", nao.url, "--goal", f"{gx},{gy}", "--out",
                 str(tmp_path / "out"), "--max-steps", "3"]) == 0
    metrics = json.loads((tmp_path / "out" / "metrics.json").read_text())
    assert (metrics["stop_reason"], metrics["steps"]) == ("step-limit", 3)
    assert nao.left_safe()


def test_a_live_run_records_and_replays_exactly(nao: FakeNao, tmp_path: Path,
                                                capsys: pytest.CaptureFixture[str]) -> None:
    assert _live(nao, tmp_path / "out", "--record", str(tmp_path / "rec")) == 0
    steps = json.loads((tmp_path / "out" / "metrics.json").read_text())["steps"]
    capsys.readouterr()
    assert main(["replay", str(tmp_path / "rec"), "--planner", "fuzzy-mdp"]) == 0
    assert f": {steps} decisions replayed with fuzzy-mdp (recorded with fuzzy-mdp): 0 differ" \
        in capsys.readouterr().out


def test_no_robot_at_the_address_is_one_line(tmp_path: Path,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["live", "--robot", "tcp://127.0.0.1:1", "--goal", "1,0", "--out",
                 str(tmp_path / "out")]) == 1
    assert capsys.readouterr().err == ("robot-nav live: cannot use the NAO at tcp://127.0.0.1:1: "
                                       "Connect error: 111: Connection refused\n")


def test_the_command_prints_that_one_line_and_nothing_from_qi(tmp_path: Path) -> None:
    # a process of its own, so that whatever qi writes to the streams itself is seen (its
    # warnings go to stdout)
    result = subprocess.run(
        [str(Path(sys.executable).parent / "robot-nav"), "live", "--robot", "tcp://127.0.0.1:1",
         "--goal", "1,0", "--out", str(tmp_path / "out")],
        capture_output=True, text=True, timeout=60, check=False)
    assert (result.returncode, result.stdout, result.stderr) == (1, "", (
        "robot-nav live: cannot use the NAO at tcp://127.0.0.1:1: Connect error: 111: "
        "Connection refused\n"))


def test_a_robot_not_reached_leaves_no_recording(tmp_path: Path,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    argv = ["live", "--robot", "tcp://127.0.0.1:1", "--goal", "1,0", "--out",
            str(tmp_path / "out"), "--record", str(tmp_path / "rec")]
    for _ in range(2):  # the second try meets the same error, not "a recording exists there"
        assert main(argv) == 1
        assert "Connection refused" in capsys.readouterr().err
    assert not (tmp_path / "rec").exists()


@pytest.mark.parametrize(("argv", "message"), [
    (["--goal", "1"], "argument --goal: expected X,Y in metres, found '1'"),
    (["--goal", "1,0", "--speed", "0"], "argument --speed: expected a number in (0, 1], found '0'"),
    (["--goal", "1,0", "--planner", "astar-oracle"],
     "robot-nav live: error: astar-oracle plans on the full map, which a real robot does not "
     "have"),
])
def test_a_bad_live_command_line_is_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                             argv: list[str], message: str) -> None:
    assert main(["live", "--robot", "tcp://127.0.0.1:1", "--out", str(tmp_path), *argv]) == 2
    assert capsys.readouterr().err.splitlines()[-1].endswith(message)
