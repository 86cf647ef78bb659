"""A NAO for the tests: the four NAOqi services a live run uses, served by a real ``qi``
session on 127.0.0.1, with the camera rendered and the walk integrated in a PyBullet world.

The services keep every call in order (``calls``), so a test can check that nothing was
left walking; ``fall_at``, ``fail_at``, ``interrupt_at`` (a move number) and ``stall_at``
(a frame number) inject a fall event, a motion error, a Ctrl-C (or ``interrupt_signal``) and a
camera that stops answering; ``silent_camera`` makes ALVideoDevice answer every request with no
image; ``stop_fails`` makes ALMotion.stopMove raise.
"""

from __future__ import annotations

import math
import os
import signal
import threading
import time
from pathlib import Path
from types import TracebackType
from typing import Any

import qi

from robot.core.motion import Move
from robot.core.nao import CameraSpec
from robot.core.scenario import Pose, Scenario
from robot.sim.walk import apply_move, relative
from robot.sim.world import World
from robot.vision import load_vision_config, rgb_to_yuyv

ROOT = Path(__file__).resolve().parents[2]
BOOT = Pose(2.0, -1.0, 0.7)
"""Where NAOqi's odometry frame puts the scenario's start: the robot booted elsewhere."""


class FakeNao:
    def __init__(self, scenario: Scenario, resolution: str = "160x120", *,
                 silent_camera: bool = False) -> None:
        self.scenario = scenario
        self.world = World(scenario, camera=CameraSpec.preset(resolution))
        self.true = scenario.start
        self.calls: list[str] = []
        self.lock = threading.Lock()
        self.fall_at: int | None = None
        self.fail_at: int | None = None
        self.interrupt_at: int | None = None
        self.interrupt_signal = signal.SIGINT
        self.stall_at: int | None = None
        self.stop_fails = False
        self.frames = self.moves = 0
        self.encoder = load_vision_config().decoder
        self.fall = _Subscriber()
        self.video = _SilentVideo(self) if silent_camera else _Video(self)
        self.session = qi.Session()
        self.session.listenStandalone("tcp://127.0.0.1:0")
        self.url = str(self.session.endpoints()[0])
        for name, service in (("ALMotion", _Motion(self)), ("ALRobotPosture", _Posture(self)),
                              ("ALVideoDevice", self.video), ("ALMemory", _Memory(self))):
            self.session.registerService(name, service)

    def log(self, call: str) -> None:
        with self.lock:
            self.calls.append(call)

    def naoqi_pose(self) -> Pose:
        """The true pose in NAOqi's odometry frame (BOOT at the start)."""
        s = self.scenario.start
        forward, left = relative(s, self.true.x, self.true.y)
        return apply_move(BOOT, Move(forward, left, self.true.yaw - s.yaw))

    def close(self) -> None:
        self.session.close()
        self.world.close()

    def __enter__(self) -> FakeNao:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()

    def left_safe(self) -> bool:
        """stopMove then rest after the last moveTo, and every camera subscription released."""
        calls = self.calls
        last = max((k for k, c in enumerate(calls) if c == "moveTo"), default=-1)
        after = calls[last + 1:]
        stopped = "stopMove" in after and "rest" in after[after.index("stopMove"):]
        return stopped and calls.count("subscribeCamera") == calls.count("unsubscribe")


class _Motion:
    def __init__(self, nao: FakeNao) -> None:
        self.nao = nao

    def wakeUp(self) -> None:
        self.nao.log("wakeUp")

    def rest(self) -> None:
        self.nao.log("rest")

    def moveInit(self) -> None:
        self.nao.log("moveInit")

    def angleInterpolation(self, names: Any, angles: Any, times: Any,
                           absolute: bool) -> None:
        self.nao.log("angleInterpolation")

    def stopMove(self) -> None:
        self.nao.log("stopMove")
        if self.nao.stop_fails:
            raise RuntimeError("ALMotion: the motion proxy is not responding")

    def getRobotPosition(self, use_sensors: bool) -> list[float]:
        p = self.nao.naoqi_pose()
        return [p.x, p.y, p.yaw]

    def moveTo(self, x: float, y: float, theta: float, config: Any) -> bool:
        nao = self.nao
        nao.log("moveTo")
        nao.moves += 1
        if nao.fail_at == nao.moves:
            raise RuntimeError("ALMotion: the left knee motor is too hot")
        if nao.interrupt_at == nao.moves:
            os.kill(os.getpid(), nao.interrupt_signal)
            time.sleep(0.3)
        if nao.fall_at == nao.moves:
            nao.fall.signal(1)
            time.sleep(0.3)  # falling takes a while; the walk is cut short
            return False
        with nao.lock:
            target = apply_move(nao.true, Move(float(x), float(y), float(theta)))
            nao.true = nao.world.advance(nao.true, target).pose
        return True


class _Posture:
    def __init__(self, nao: FakeNao) -> None:
        self.nao = nao

    def goToPosture(self, name: str, speed: float) -> bool:
        self.nao.log(f"goToPosture {name}")
        return True


@qi.multiThreaded()
class _Video:
    def __init__(self, nao: FakeNao) -> None:
        self.nao = nao
        self.subscribed: list[tuple[int, int, int, int]] = []

    def subscribeCamera(self, name: str, camera: int, resolution: int, space: int,
                        fps: int) -> str:
        self.nao.log("subscribeCamera")
        self.subscribed.append((camera, resolution, space, fps))
        return f"{name}_0"

    def unsubscribe(self, handle: str) -> bool:
        self.nao.log("unsubscribe")
        return True

    @qi.bind("(iiiiiir)", [qi.String])
    def getImageRemote(self, handle: str) -> tuple[int, ...] | None:
        nao = self.nao
        nao.frames += 1
        if nao.stall_at is not None and nao.frames >= nao.stall_at:
            time.sleep(3.0)  # the camera hangs
        with nao.lock:
            frame = rgb_to_yuyv(nao.world.render(nao.true), nao.encoder)
        height, width = frame.shape[:2]
        seconds = time.time()
        return (width, height, 2, 9, int(seconds), int(math.modf(seconds)[0] * 1e6),
                frame.tobytes())


@qi.multiThreaded()
class _SilentVideo(_Video):
    """A camera that never has an image: getImageRemote answers None, as NAOqi does."""

    @qi.bind(qi.Dynamic, [qi.String])
    def getImageRemote(self, handle: str) -> None:  # type: ignore[override]
        self.nao.frames += 1


class _Subscriber:
    def __init__(self) -> None:
        self.signal = qi.Signal("(m)")


class _Memory:
    def __init__(self, nao: FakeNao) -> None:
        self.nao = nao

    def subscriber(self, key: str) -> Any:
        self.nao.log(f"subscriber {key}")
        return self.nao.fall
