"""A real NAO through NAOqi (the ``qi`` SDK, the ``nao`` extra) as a `robot.core.robot.Robot`.

- Camera: ALVideoDevice's bottom camera, YUV422, kQQVGA 160x120 (or kQVGA, kVGA), polled
  with ``getImageRemote``; a frame that does not come within ``frame_timeout_s`` ends the run.
- Odometry: ALMotion's ``getRobotPosition(True)`` (from the joint sensors), expressed in the
  pose the robot stood in at ``start()``, so x is forward at the start and y left.
- Walk: ``moveTo(forward, left, turn)`` with ``MaxStepFrequency`` as the speed limit, after
  ``wakeUp``, ALRobotPosture's ``StandInit`` and the camera's head pitch; ``stop()`` calls
  ``stopMove`` and ``rest`` and unsubscribes the camera and the fall event.
- Safety: ALMemory's ``robotHasFallen`` event, a frame timeout and a move that takes far
  longer than it should raise `RobotStopped`; the run's ``finally`` calls ``stop()``.
"""

from __future__ import annotations

import math
import threading
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..core.angles import wrap_angle
from ..core.arrays import ByteArray
from ..core.motion import Move
from ..core.nao import RESOLUTIONS, CameraSpec
from ..core.robot import RobotError, RobotStopped
from ..core.scenario import Pose

__all__ = ["FALL_EVENT", "NaoqiRobot", "NaoqiSettings"]

BOTTOM_CAMERA = 1
YUV422 = 9  # kYUV422ColorSpace: Y0 U Y1 V, two bytes a pixel
CAMERA_RESOLUTIONS = {"160x120": 0, "320x240": 1, "640x480": 2}  # kQQVGA, kQVGA, kVGA
FALL_EVENT = "robotHasFallen"
_POLL_S = 0.02


@dataclass(frozen=True)
class NaoqiSettings:
    """How the NAO is driven; the defaults suit a first walk on a clear floor."""

    resolution: str = "160x120"
    fps: int = 15
    frame_timeout_s: float = 2.0
    speed: float = 0.5
    """The speed limit: ``MaxStepFrequency``, a fraction in (0, 1] of the walk's fastest."""
    head_pitch_rad: float = CameraSpec().head_pitch_rad
    """HeadPitch held while walking, as the simulated camera and the vision's cells assume."""
    stand_speed: float = 0.5

    def __post_init__(self) -> None:
        if self.resolution not in CAMERA_RESOLUTIONS:
            raise ValueError(f"resolution: expected one of {', '.join(CAMERA_RESOLUTIONS)}, "
                             f"found {self.resolution!r}")
        if not 0 < self.speed <= 1:
            raise ValueError(f"speed: expected a number in (0, 1], found {self.speed!r}")
        if not self.frame_timeout_s > 0:
            raise ValueError(f"frame timeout: expected a number > 0, found "
                             f"{self.frame_timeout_s!r}")

    def move_timeout_s(self, move: Move) -> float:
        """A generous bound on one ``moveTo``: 5 cm/s and 0.2 rad/s at the slowest, plus 10 s."""
        return 10.0 + (move.distance / 0.05 + abs(move.turn) / 0.2) / self.speed


class NaoqiRobot:
    """A NAO at ``url`` (``tcp://IP:9559``); connects on construction, walks after ``start()``."""

    def __init__(self, url: str, settings: NaoqiSettings | None = None) -> None:
        try:
            import qi
        except ImportError:
            raise RobotError("the qi package is missing: install the nao extra "
                             "(pip install 'fuzzyrules[nao]')") from None
        self.settings = settings or NaoqiSettings()
        self.url = url
        # a session made without a qi.Application warns that it guesses the SDK's paths,
        # which nothing here uses: that line on stderr would only hide the run's own
        qi.logging.setFilters("qi.path.sdklayout=error")
        self._session = qi.Session()
        try:
            self._session.connect(url)
            self._motion = self._session.service("ALMotion")
            self._posture = self._session.service("ALRobotPosture")
            self._video = self._session.service("ALVideoDevice")
            self._memory = self._session.service("ALMemory")
        except RuntimeError as exc:
            self._session.close()
            raise RobotError(f"cannot use the NAO at {url}: {_first_line(exc)}") from None
        self._fallen = threading.Event()
        self._fall_signal: Any = None
        self._fall_link: Any = None
        self._camera: str | None = None
        self._origin: Pose | None = None
        self._started = False

    # --- the Robot protocol ------------------------------------------------------------------

    def start(self) -> None:
        s = self.settings
        self._started = True
        self._fall_signal = self._memory.subscriber(FALL_EVENT).signal
        self._fall_link = self._fall_signal.connect(self._on_fall)
        self._motion.wakeUp()
        if not self._posture.goToPosture("StandInit", s.stand_speed):
            raise RobotError("ALRobotPosture could not reach StandInit")
        self._motion.angleInterpolation(["HeadYaw", "HeadPitch"], [0.0, s.head_pitch_rad],
                                        [1.0, 1.0], True)
        self._motion.moveInit()
        self._camera = str(self._video.subscribeCamera(
            "robot-nav", BOTTOM_CAMERA, CAMERA_RESOLUTIONS[s.resolution], YUV422, s.fps))
        self._origin = self._absolute()
        self._check_fall()

    def frame(self) -> ByteArray:
        self._check_fall()
        if self._camera is None:
            raise RobotError("frame(): the robot is not started")
        timeout = self.settings.frame_timeout_s
        deadline = time.monotonic() + timeout
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                raise RobotStopped("frame-timeout", f"no camera frame within {timeout:g} s")
            future = self._video.getImageRemote(self._camera, _async=True)
            try:
                image = future.value(max(1, int(left * 1000)))
            except RuntimeError as exc:
                if future.isFinished():
                    raise RobotError(f"ALVideoDevice.getImageRemote failed: "
                                     f"{_first_line(exc)}") from None
                future.cancel()
                continue  # the deadline has passed: the check above reports it
            if image is not None:
                return self._yuyv(image)
            time.sleep(min(_POLL_S, max(0.0, deadline - time.monotonic())))

    def odometry(self) -> Pose:
        if self._origin is None:
            raise RobotError("odometry(): the robot is not started")
        now, o = self._absolute(), self._origin
        dx, dy = now.x - o.x, now.y - o.y
        c, s = math.cos(o.yaw), math.sin(o.yaw)
        return Pose(c * dx + s * dy, -s * dx + c * dy, wrap_angle(now.yaw - o.yaw))

    def move(self, move: Move) -> None:
        self._check_fall()
        config = [["MaxStepFrequency", self.settings.speed]]
        future = self._motion.moveTo(move.forward, move.left, move.turn, config, _async=True)
        timeout = self.settings.move_timeout_s(move)
        deadline = time.monotonic() + timeout
        while not future.isFinished():
            self._check_fall()
            if time.monotonic() > deadline:
                raise RobotStopped("move-timeout", f"a {move.distance:.2f} m move took more "
                                                   f"than {timeout:.0f} s")
            future.wait(int(_POLL_S * 1000))
        if future.hasError():
            raise RobotError(f"ALMotion.moveTo failed: {_first_line(future.error())}")
        self._check_fall()

    def stop(self) -> None:
        """stopMove and rest, then the camera and the fall event let go; every step is tried,
        and a failure of any is raised after, since the robot may then still be walking."""
        if not self._started:
            return
        self._started = False
        failed = []
        steps = [("ALMotion.stopMove", self._motion.stopMove), ("ALMotion.rest", self._motion.rest)]
        if self._camera is not None:
            camera, self._camera = self._camera, None
            steps.append(("ALVideoDevice.unsubscribe", lambda: self._video.unsubscribe(camera)))
        if self._fall_link is not None:
            signal, link, self._fall_link = self._fall_signal, self._fall_link, None
            steps.append(("the fall event", lambda: signal.disconnect(link)))
        for name, call in steps:
            try:
                call()
            except RuntimeError as exc:
                failed.append(f"{name}: {_first_line(exc)}")
        if failed:
            raise RobotError("stopping the NAO failed, it may still be walking: "
                             + "; ".join(failed))

    def close(self) -> None:
        self._session.close()

    # --- helpers -----------------------------------------------------------------------------

    @property
    def fallen(self) -> bool:
        return self._fallen.is_set()

    def _on_fall(self, value: object) -> None:
        if value:
            self._fallen.set()

    def _check_fall(self) -> None:
        if self._fallen.is_set():
            raise RobotStopped("fallen", f"the robot fell (ALMemory {FALL_EVENT})")

    def _absolute(self) -> Pose:
        x, y, yaw = self._motion.getRobotPosition(True)
        return Pose(float(x), float(y), float(yaw))

    def _yuyv(self, image: Any) -> ByteArray:
        """The YUYV array of a ``getImageRemote`` answer [width, height, layers, colour
        space, seconds, microseconds, bytes, ...], checked against what was subscribed."""
        width, height, layers, space, data = (image[0], image[1], image[2], image[3],
                                              image[6])
        wanted = RESOLUTIONS[self.settings.resolution]
        if (width, height) != wanted or layers != 2 or space != YUV422:
            raise RobotError(f"ALVideoDevice sent a {width}x{height} image of {layers} layers "
                             f"in colour space {space}, not the {wanted[0]}x{wanted[1]} "
                             f"YUV422 ({YUV422}) subscribed")
        if not isinstance(data, bytes | bytearray | memoryview) or len(data) != width * height * 2:
            size = len(data) if hasattr(data, "__len__") else "no"
            raise RobotError(f"ALVideoDevice sent {size} bytes of image data of type "
                             f"{type(data).__name__}, expected {width * height * 2} bytes")
        return np.frombuffer(bytes(data), np.uint8).reshape(height, width, 2).copy()


def _first_line(exc: object) -> str:
    return (str(exc).strip().splitlines() or [type(exc).__name__])[0]
