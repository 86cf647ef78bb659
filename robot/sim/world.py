"""The PyBullet world of one scenario: the only module that imports pybullet.

Every body is built from primitive shapes (no URDF, mesh or download): a green floor, red
walls just outside the arena border, red boxes and cylinders, yellow danger patches a few
millimetres thick without collision, a blue goal disc, and the NAO from ``nao.py`` with a
capsule collision body. Each World owns a private physics client, so several can live in
one process. The robot is kinematic: poses are set, never simulated, and contact is
queried with ``getClosestPoints`` (a kinematic body gets no contact points from stepping).
"""

from __future__ import annotations

import math
import os
import sys
import weakref
from dataclasses import dataclass
from types import ModuleType, TracebackType
from typing import Any

import numpy as np

from ..core.angles import wrap_angle
from ..core.arrays import ByteArray
from ..core.nao import NAO, CameraSpec
from ..core.scenario import BoxObstacle, Danger, DangerBox, Obstacle, Pose, Scenario
from .camera import projection_matrix, view_matrix

__all__ = ["Advance", "Palette", "World"]


def _connect(gui: bool) -> tuple[ModuleType, int]:
    """pybullet and a new physics client of it. pybullet announces its build time on stderr
    when first imported, amid progress lines, so file descriptor 2 is silenced around the
    import and the connect call only: importing this module redirects nothing."""
    sys.stderr.flush()
    saved = os.dup(2)
    try:
        with open(os.devnull, "wb") as null:
            os.dup2(null.fileno(), 2)
            import pybullet

            return pybullet, int(pybullet.connect(pybullet.GUI if gui else pybullet.DIRECT))
    finally:
        os.dup2(saved, 2)
        os.close(saved)


RGB = tuple[int, int, int]

WALL_HEIGHT = 0.30
WALL_THICKNESS = 0.10
DANGER_TOP = 0.002
"""Danger patches are 2 mm mats on the floor, so they never z-fight with it."""
MARKER_TOP = 0.004
MARKER_RADIUS = 0.10
"""The blue target disc: 0.2 m wide, the upper end of NOTES.md's 0.1-0.2 m."""
_CAPSULE_TOP = NAO.height - NAO.radius
"""The capsule's straight part spans z in [0, height - radius]: its lower cap is sunk below
the floor so the robot's footprint is a full disc at every obstacle height up to 0.433 m,
which is what the 2-D maps and the oracle assume."""


@dataclass(frozen=True)
class Palette:
    """Colours of the world, 0-255; with ambient-only lighting they render exactly."""

    floor: RGB = (0, 255, 0)
    obstacle: RGB = (255, 0, 0)
    danger: RGB = (255, 255, 0)
    target: RGB = (0, 0, 255)
    robot: RGB = (230, 230, 230)
    robot_joints: RGB = (120, 120, 120)


@dataclass(frozen=True)
class Advance:
    """Outcome of a commanded step: where the robot ended and whether contact stopped it."""

    pose: Pose
    contact: bool
    fraction: float
    """Fraction of the commanded translation actually walked."""


def _rgba(rgb: RGB, alpha: float = 1.0) -> list[float]:
    return [rgb[0] / 255, rgb[1] / 255, rgb[2] / 255, alpha]


def _yaw_quat(yaw: float) -> list[float]:
    return [0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2)]


class World:
    """A scenario built in its own PyBullet client; use as a context manager or ``close()``."""

    def __init__(self, scenario: Scenario, camera: CameraSpec | None = None,
                 gui: bool = False, palette: Palette | None = None) -> None:
        self.scenario = scenario
        self.camera = camera or CameraSpec()
        self.palette = palette or Palette()
        self._p, self._cid = _connect(gui)
        if self._cid < 0:
            raise RuntimeError("pybullet could not open a physics client")
        self._finalizer = weakref.finalize(self, self._p.disconnect, physicsClientId=self._cid)
        self._obstacles: list[int] = []
        self._build_scene()
        self._robot = self._build_robot()
        self._pose = scenario.start
        self.place_robot(scenario.start)
        self._projection = projection_matrix(self.camera)

    # --- lifetime --------------------------------------------------------------------------

    def close(self) -> None:
        self._finalizer()

    def __enter__(self) -> World:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()

    # --- building --------------------------------------------------------------------------

    def _body(self, shape: int, half: list[float] | None = None, radius: float = 0.0,
              length: float = 0.0, rgb: RGB = (0, 0, 0), position: tuple[float, ...] = (0, 0, 0),
              yaw: float = 0.0, collide: bool = True) -> int:
        """One static body of a primitive shape, visual and (optionally) collision."""
        kw = {"halfExtents": half} if half is not None else {"radius": radius, "length": length}
        visual = self._p.createVisualShape(shape, rgbaColor=_rgba(rgb), physicsClientId=self._cid,
                                           **kw)
        collision = -1
        if collide:
            ckw = dict(kw) if half is not None else {"radius": radius, "height": length}
            collision = self._p.createCollisionShape(shape, physicsClientId=self._cid, **ckw)
        return int(self._p.createMultiBody(0.0, collision, visual, basePosition=list(position),
                                     baseOrientation=_yaw_quat(yaw), physicsClientId=self._cid))

    def _build_scene(self) -> None:
        p = self._p
        s, pal = self.scenario, self.palette
        w, h = s.arena_size
        t, half_h = WALL_THICKNESS, WALL_HEIGHT / 2
        self._body(p.GEOM_BOX, [w / 2 + t, h / 2 + t, 0.005], rgb=pal.floor,
                   position=(0, 0, -0.005), collide=False)
        for sign in (-1, 1):
            self._obstacles.append(self._body(p.GEOM_BOX, [w / 2 + t, t / 2, half_h],
                                              rgb=pal.obstacle,
                                              position=(0, sign * (h + t) / 2, half_h)))
            self._obstacles.append(self._body(p.GEOM_BOX, [t / 2, h / 2, half_h],
                                              rgb=pal.obstacle,
                                              position=(sign * (w + t) / 2, 0, half_h)))
        self._obstacles += [self._obstacle(o) for o in s.obstacles]
        for d in s.danger:
            self._danger(d)
        self._body(p.GEOM_CYLINDER, radius=MARKER_RADIUS, length=MARKER_TOP - DANGER_TOP,
                   rgb=pal.target, position=(s.goal.x, s.goal.y, (MARKER_TOP + DANGER_TOP) / 2),
                   collide=False)

    def _obstacle(self, o: Obstacle) -> int:
        if isinstance(o, BoxObstacle):
            sx, sy, sz = o.size
            return self._body(self._p.GEOM_BOX, [sx / 2, sy / 2, sz / 2],
                              rgb=self.palette.obstacle, position=(*o.center, sz / 2), yaw=o.yaw)
        return self._body(self._p.GEOM_CYLINDER, radius=o.radius, length=o.height,
                          rgb=self.palette.obstacle, position=(*o.center, o.height / 2))

    def _danger(self, d: Danger) -> int:
        at = (*d.center, DANGER_TOP / 2)
        if isinstance(d, DangerBox):
            return self._body(self._p.GEOM_BOX, [d.size[0] / 2, d.size[1] / 2, DANGER_TOP / 2],
                              rgb=self.palette.danger, position=at, yaw=d.yaw, collide=False)
        return self._body(self._p.GEOM_CYLINDER, radius=d.radius, length=DANGER_TOP,
                          rgb=self.palette.danger, position=at, collide=False)

    def _build_robot(self) -> int:
        """The NAO: a capsule collision base and box/sphere visual links on fixed joints."""
        p = self._p
        c, n, pal = self._cid, NAO, self.palette
        capsule = p.createCollisionShape(p.GEOM_CAPSULE, radius=n.radius, height=_CAPSULE_TOP,
                                         collisionFramePosition=[0, 0, _CAPSULE_TOP / 2],
                                         physicsClientId=c)
        hip_z, ankle_z = n.torso_z_standinit - n.hip_offset_z, n.foot_height
        tx, ty, tz = n.torso_size
        lx, ly = n.leg_size
        fx, fy, fz = n.foot_size
        parts: list[tuple[dict[str, Any], RGB, tuple[float, float, float]]] = [
            ({"shapeType": p.GEOM_BOX, "halfExtents": [tx / 2, ty / 2, tz / 2]}, pal.robot,
             (0, 0, n.torso_z_standinit + 0.04)),
            ({"shapeType": p.GEOM_SPHERE, "radius": n.head_radius}, pal.robot,
             (0, 0, n.torso_z_standinit + n.neck_offset_z + 0.06)),
        ]
        for side in (-1, 1):
            parts.append(({"shapeType": p.GEOM_BOX, "halfExtents": [
                lx / 2, ly / 2, (hip_z - ankle_z) / 2]}, pal.robot_joints,
                (0, side * n.hip_offset_y, (hip_z + ankle_z) / 2)))
            parts.append(({"shapeType": p.GEOM_BOX, "halfExtents": [fx / 2, fy / 2, fz / 2]},
                          pal.robot, (n.foot_forward, side * n.hip_offset_y, fz / 2)))
        visuals = [p.createVisualShape(rgbaColor=_rgba(rgb), physicsClientId=c, **kw)
                   for kw, rgb, _ in parts]
        k = len(parts)
        body = p.createMultiBody(
            n.mass, capsule, -1, basePosition=[0, 0, 0],
            linkMasses=[0.0] * k, linkCollisionShapeIndices=[-1] * k,
            linkVisualShapeIndices=visuals, linkPositions=[list(pos) for _, _, pos in parts],
            linkOrientations=[[0, 0, 0, 1]] * k, linkInertialFramePositions=[[0, 0, 0]] * k,
            linkInertialFrameOrientations=[[0, 0, 0, 1]] * k, linkParentIndices=[0] * k,
            linkJointTypes=[p.JOINT_FIXED] * k, linkJointAxis=[[0, 0, 1]] * k,
            physicsClientId=c)
        self._robot_colours = [rgb for _, rgb, _ in parts]
        return int(body)

    # --- robot pose and camera ---------------------------------------------------------------

    @property
    def robot_pose(self) -> Pose:
        return self._pose

    def place_robot(self, pose: Pose) -> None:
        """Put the robot (kinematically) at ``pose``."""
        self._pose = pose
        self._set_body(pose)

    def _set_body(self, pose: Pose) -> None:
        self._p.resetBasePositionAndOrientation(self._robot, [pose.x, pose.y, 0.0],
                                          _yaw_quat(pose.yaw), physicsClientId=self._cid)

    def _robot_alpha(self, alpha: float) -> None:
        for link, rgb in enumerate(self._robot_colours):
            self._p.changeVisualShape(self._robot, link, rgbaColor=_rgba(rgb, alpha),
                                physicsClientId=self._cid)

    def render(self, pose: Pose | None = None, hide_robot: bool = True) -> ByteArray:
        """The bottom camera's (H, W, 3) uint8 RGB frame, robot at ``pose`` (or where it is).

        Tiny renderer, ambient light only (no diffuse, specular or shadow), so every face
        shows its palette colour exactly. The robot is made transparent while rendering.
        """
        p = self._p
        if pose is not None:
            self.place_robot(pose)
        cam = self.camera
        if hide_robot:
            self._robot_alpha(0.0)
        try:
            _, _, rgba, _, _ = p.getCameraImage(
                cam.width, cam.height, view_matrix(cam, self._pose), self._projection,
                renderer=p.ER_TINY_RENDERER, lightAmbientCoeff=1.0, lightDiffuseCoeff=0.0,
                lightSpecularCoeff=0.0, shadow=0, flags=p.ER_NO_SEGMENTATION_MASK,
                physicsClientId=self._cid)
        finally:
            if hide_robot:
                self._robot_alpha(1.0)
        return np.asarray(rgba, dtype=np.uint8).reshape(cam.height, cam.width, 4)[:, :, :3].copy()

    # --- contact -----------------------------------------------------------------------------

    def clearance(self, pose: Pose, max_distance: float = 0.5) -> float:
        """Smallest signed distance from the capsule at ``pose`` to any obstacle or wall.

        Negative means overlap; ``math.inf`` when nothing lies within ``max_distance``.
        The robot is put back where it was.
        """
        p = self._p
        self._set_body(pose)
        try:
            r = NAO.radius + max_distance
            near = p.getOverlappingObjects([pose.x - r, pose.y - r, -1.0],
                                           [pose.x + r, pose.y + r, NAO.height + 1.0],
                                           physicsClientId=self._cid) or ()
            best = math.inf
            candidates = {body for body, _ in near} & set(self._obstacles)
            for body in sorted(candidates):
                for point in p.getClosestPoints(self._robot, body, max_distance, linkIndexA=-1,
                                                physicsClientId=self._cid):
                    best = min(best, point[8])
            return best
        finally:
            self._set_body(self._pose)

    def collides(self, pose: Pose) -> bool:
        """Whether the capsule at ``pose`` overlaps an obstacle or a wall."""
        return self.clearance(pose, max_distance=0.0) < 0.0

    def advance(self, start: Pose, target: Pose, sample: float = 0.02,
                tolerance: float = 0.002) -> Advance:
        """Walk the straight segment start -> target, stopping before the first contact.

        The segment is sampled every ``sample`` metres; at the first colliding sample the last
        free point is found by bisection to ``tolerance``. The heading turns in proportion to
        the distance walked. A robot that starts in contact may only move to poses with more
        clearance. The robot is left at the returned pose.
        """
        if self.collides(start):
            free = self.clearance(target, 0.0) >= self.clearance(start, 0.0)
            result = Advance(target if free else start, contact=not free, fraction=float(free))
        else:
            result = self._sweep(start, target, sample, tolerance)
        self.place_robot(result.pose)
        return result

    def _sweep(self, start: Pose, target: Pose, sample: float, tolerance: float) -> Advance:
        length = math.hypot(target.x - start.x, target.y - start.y)
        steps = max(1, math.ceil(length / sample))
        free_t = 0.0
        for k in range(1, steps + 1):
            t = k / steps
            if self.collides(_lerp(start, target, t)):
                hit_t = t
                while (hit_t - free_t) * length > tolerance:
                    mid = (free_t + hit_t) / 2
                    if self.collides(_lerp(start, target, mid)):
                        hit_t = mid
                    else:
                        free_t = mid
                return Advance(_lerp(start, target, free_t), contact=True, fraction=free_t)
            free_t = t
        return Advance(target, contact=False, fraction=1.0)


def _lerp(a: Pose, b: Pose, t: float) -> Pose:
    """The pose a fraction ``t`` along a -> b, turning the short way."""
    turn = wrap_angle(b.yaw - a.yaw)
    return Pose(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), wrap_angle(a.yaw + t * turn))
