"""The robot's vision (paper §2): a NAO camera frame (YUV422) -> the 5x5 ViewGrid.

Each stage is a pure function: ``yuyv_to_rgb`` (eq. 1) -> ``low_pass`` (§2.2) -> ``segment``
and ``mode_filter`` (§2.3) -> ``dilate`` (§2.4) -> ``view_grid`` on ``cell_bounds`` (§3).
``VisionPipeline`` chains them with one ``VisionConfig`` (robot/vision/vision.yaml, read by
`robot.vision.config` and re-exported here).
Pixel labels are 0..3 for ``CLASSES`` and ``UNKNOWN`` (4) for colours of no class; the cell
layout (``cell_bounds``) lives in ``robot.core.grid`` and is re-exported here.
"""

from __future__ import annotations

import functools
import threading
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, TypeVar

import cv2
import numpy as np
from numpy.typing import NDArray

from robot.core.arrays import ByteArray
from robot.core.grid import CLASSES, SHAPE, CellBounds, ViewGrid, cell_bounds
from robot.vision.config import (
    AUTHORS_WIDTH,
    DECODERS,
    LABELS,
    MAX_PROTOTYPES,
    UNKNOWN,
    Prototype,
    VisionConfig,
    VisionError,
    is_int,
    is_odd,
    load_vision_config,
)

if TYPE_CHECKING:
    from cv2.typing import MatLike

__all__ = [
    "AUTHORS_WIDTH", "DECODERS", "LABELS", "UNKNOWN", "CellBounds", "Prototype", "VisionConfig",
    "VisionError", "VisionPipeline", "VisionStages", "cell_bounds", "dilate", "load_vision_config",
    "low_pass", "mode_filter", "rgb_to_yuyv", "segment", "shrink", "view_grid", "yuyv_to_rgb",
]

_Scalar = TypeVar("_Scalar", bound=np.generic)


def _frozen(array: NDArray[_Scalar]) -> NDArray[_Scalar]:
    array.setflags(write=False)
    return array


def _bytes(image: MatLike) -> ByteArray:
    """An OpenCV result as the uint8 array it is here: the stubs type every result as any
    numeric Mat, and ``np.asarray`` of a uint8 array returns that very array."""
    return np.asarray(image, dtype=np.uint8)


def _affine(matrix: list[list[float]], offset: list[float]) -> NDArray[np.float32]:
    """A 3x4 float32 matrix [M | offset] for cv2.transform."""
    return _frozen(np.hstack([np.array(matrix), np.array(offset)[:, None]]).astype(np.float32))


# Eq. 1 with U and V centred at 128: RGB = M (Y, U - 128, V - 128).
_EQ1 = [[1.0, 0.0, 1.13983], [1.0, -0.39465, -0.58060], [1.0, 2.03211, 0.0]]
_PAPER_DECODE = _affine(_EQ1, [-128 * (r[1] + r[2]) for r in _EQ1])
# BT.601 studio range (Y 16..235, U and V 16..240): the inverse of OpenCV's YUYV decoder.
_BT601_ENCODE = _affine([[65.481 / 255, 128.553 / 255, 24.966 / 255],
                         [-37.797 / 255, -74.203 / 255, 112.0 / 255],
                         [112.0 / 255, -93.786 / 255, -18.214 / 255]], [16.0, 128.0, 128.0])


# ---------------------------------------------------------------- input checks


def _check_image(image: object, channels: int, what: str) -> ByteArray:
    """Return ``image`` if it is a non-empty uint8 (H, W[, channels]) array, else raise."""
    layout = "(H, W)" if channels == 1 else f"(H, W, {channels})"
    if not isinstance(image, np.ndarray):
        raise VisionError(f"expected {what} as a numpy array, got {type(image).__name__}")
    ndim = 2 if channels == 1 else 3
    if image.ndim != ndim or (channels > 1 and image.shape[2] != channels):
        raise VisionError(f"expected {what} of shape {layout}, got {image.shape}")
    if image.dtype != np.uint8:
        raise VisionError(f"expected {what} of dtype uint8, got {image.dtype}")
    if image.size == 0:
        raise VisionError(f"expected {what} with at least one pixel, got shape {image.shape}")
    return image


def _check_frame(frame: object) -> ByteArray:
    return _check_even_width(_check_image(frame, 2, "a YUYV frame"))


def _check_even_width(image: ByteArray) -> ByteArray:
    if image.shape[1] % 2:
        raise VisionError("YUYV needs an even width (one U, V pair per two pixels), "
                          f"got width {image.shape[1]}")
    return image


def _check_labels(labels: object) -> ByteArray:
    labels = _check_image(labels, 1, "a label image")
    if int(labels.max()) > UNKNOWN:
        raise VisionError(f"expected labels 0..{UNKNOWN}, found {int(labels.max())}")
    return labels


def _check_odd(value: object, name: str) -> int:
    if not is_odd(value):
        raise VisionError(f"{name}: expected an odd integer >= 1, found {value!r}")
    return int(value)


# ---------------------------------------------------------------- colour (§2.1, eq. 1)


def yuyv_to_rgb(frame: ByteArray, method: str = "paper") -> ByteArray:
    """Decode a YUYV (YUV422) uint8 frame (H, W, 2) to RGB (H, W, 3) uint8.

    ``"paper"`` applies eq. 1 (analog YUV, U and V centred at 128); ``"bt601"`` is OpenCV's
    studio-range BT.601 decoder (``COLOR_YUV2RGB_YUYV``).
    """
    frame = _check_frame(frame)
    if method not in DECODERS:
        raise VisionError(f"unknown decoder {method!r}, expected one of {', '.join(DECODERS)}")
    return _decode(frame, method)


def _decode(frame: ByteArray, method: str) -> ByteArray:
    if method == "bt601":
        return _bytes(cv2.cvtColor(frame, cv2.COLOR_YUV2RGB_YUYV))
    h, w = frame.shape[:2]
    yuv = np.empty((h, w // 2, 6), np.uint8)  # per pixel pair: Y0 U V Y1 U V
    cv2.mixChannels([np.ascontiguousarray(frame).reshape(h, w // 2, 4)], [yuv], _PAIR_TO_YUV)
    return _bytes(cv2.transform(yuv.reshape(h, w, 3), _PAPER_DECODE))


# mixChannels' (from, to) pairs: a YUYV pixel pair Y0 U Y1 V -> two YUV pixels Y0 U V Y1 U V.
_PAIR_TO_YUV = [0, 0, 1, 1, 3, 2, 2, 3, 1, 4, 3, 5]


def rgb_to_yuyv(rgb: ByteArray, method: str = "bt601") -> ByteArray:
    """Encode RGB (H, W, 3) uint8 as a YUYV frame (H, W, 2), chroma averaged per pixel pair.

    ``"bt601"`` is the inverse of OpenCV's YUYV decoder (what a digital camera delivers);
    ``"paper"`` is the inverse of eq. 1 (``cv2.COLOR_RGB2YUV``; U and V clip for saturated
    colours, because analog YUV needs more than 8 bits).
    """
    rgb = _check_even_width(_check_image(rgb, 3, "an RGB image"))
    h, w = rgb.shape[:2]
    if method == "bt601":
        yuv = cv2.transform(rgb, _BT601_ENCODE)
    elif method == "paper":
        yuv = cv2.cvtColor(rgb, cv2.COLOR_RGB2YUV)
    else:
        raise VisionError(f"unknown encoder {method!r}, expected one of {', '.join(DECODERS)}")
    chroma = yuv[:, :, 1:].reshape(h, w // 2, 2, 2).astype(np.uint16)  # [row, pair, pixel, U/V]
    frame = np.empty((h, w, 2), np.uint8)
    frame[:, :, 0] = yuv[:, :, 0]
    frame[:, :, 1] = ((chroma[:, :, 0] + chroma[:, :, 1] + 1) >> 1).reshape(h, w)
    return frame


def shrink(frame: ByteArray, width: int) -> ByteArray:
    """Area-average a YUYV frame down to ``width`` pixels wide (aspect kept), still as YUYV.

    Decoding is affine, so averaging before it equals averaging the decoded RGB (up to
    rounding and clipping) at a fraction of the cost. Narrower frames are returned as they are.
    """
    frame = _check_frame(frame)
    if not is_int(width) or width < 2 or width % 2:
        raise VisionError(f"shrink: expected an even width >= 2, found {width!r}")
    h, w = frame.shape[:2]
    if w <= width:
        return frame
    size = (width, max(1, (2 * h * width + w) // (2 * w)))
    luma = _area_resize(_bytes(cv2.extractChannel(frame, 0)), size)
    pairs = _area_resize(np.ascontiguousarray(frame).reshape(h, w // 2, 4), (width // 2, size[1]))
    out = np.empty((size[1], width, 2), np.uint8)
    out[:, :, 0] = luma
    out[:, :, 1] = pairs[:, :, 1::2].reshape(size[1], width)  # the pairs' U, V; Y0, Y1 dropped
    return out


def _area_resize(image: ByteArray, size: tuple[int, int]) -> ByteArray:
    """Exact 2x2 means while they fit (fast), then OpenCV's area interpolation."""
    while (image.shape[1] >= 2 * size[0] and image.shape[0] >= 2 * size[1]
           and image.shape[1] % 2 == 0 and image.shape[0] % 2 == 0):
        half = (image.shape[1] // 2, image.shape[0] // 2)
        image = _bytes(cv2.resize(image, half, interpolation=cv2.INTER_LINEAR))
    if (image.shape[1], image.shape[0]) != size:
        image = _bytes(cv2.resize(image, size, interpolation=cv2.INTER_AREA))
    return image


# ---------------------------------------------------------------- filters and segmentation


def low_pass(rgb: ByteArray, ksize: int = 3) -> ByteArray:
    """Gaussian low-pass filter (§2.2) with a ksize x ksize kernel; 1 leaves the image as is.

    The kernel is cv2.GaussianBlur's, applied with sepFilter2D: for frames this small,
    GaussianBlur's thread pool costs more than the filter.
    """
    return _low_pass(_check_image(rgb, 3, "an RGB image"), _check_odd(ksize, "low_pass.ksize"))


def _low_pass(rgb: ByteArray, ksize: int) -> ByteArray:
    if ksize == 1:
        return rgb.copy()
    kernel = _gaussian_kernel(ksize)
    return _bytes(cv2.sepFilter2D(rgb, -1, kernel, kernel, borderType=cv2.BORDER_REFLECT_101))


@functools.lru_cache(maxsize=4)
def _gaussian_kernel(ksize: int) -> NDArray[np.float64]:
    return _frozen(np.asarray(cv2.getGaussianKernel(ksize, 0), dtype=np.float64))


@dataclass(frozen=True, eq=False)
class _Classifier:
    """Nearest prototype p as the argmax of the linear score 2 q.x - 2 q.c - |q|^2, with
    q = p - c and c = (128, 128, 128). Scores are scaled by ``slots`` and carry the
    prototype's tag in their low bits, so one ``max`` over prototypes also names the winner
    (ties go to the earlier prototype). With at most 16 prototypes in [-255, 510]^3 the
    products, their sums and the bias are integers below 2**24, hence exact in float32 in any
    order of summation. Scores come three prototypes at a time from one cv2.transform (a 3x4
    affine matrix, OpenCV's fast 3-to-3 path; the last group repeats its final row, which
    changes no maximum), folded with cv2.max, then over the three channels: a BLAS matrix
    product would start its thread pool, which on a busy machine costs ten times the product,
    and cv2.transform to more than three channels takes a slow generic path."""

    rows: tuple[NDArray[np.float32], ...]  # ceil(n / 3) x (3, 4): [weights, bias] per prototype
    lut: ByteArray  # (256,): low byte -> label; prototype k's tag is slots - 1 - k

    @classmethod
    def of(cls, prototypes: Sequence[Prototype]) -> _Classifier:
        n = len(prototypes)
        if not 1 <= n <= MAX_PROTOTYPES:
            raise VisionError(f"segmentation.prototypes: expected 1 to {MAX_PROTOTYPES} "
                              f"prototypes, found {n}")
        q = np.array([proto.point for proto in prototypes], dtype=np.float64) - 128
        slots = 1 << max(1, (n - 1).bit_length())
        tags = slots - 1 - np.arange(n)
        bias = slots * (-256 * q.sum(axis=1) - (q * q).sum(axis=1)) + tags
        labels = np.full(slots, UNKNOWN, np.uint8)
        labels[tags] = [LABELS.index(proto.label) for proto in prototypes]
        lut = labels[np.arange(256) % slots]  # indexed by the low byte of a packed score
        affine = np.hstack([2 * slots * q, bias[:, None]]).astype(np.float32)
        padded = affine[np.minimum(np.arange(-(-n // 3) * 3), n - 1)]
        return cls(tuple(_frozen(padded[k:k + 3]) for k in range(0, len(padded), 3)),
                   _frozen(lut))

    def __call__(self, rgb: ByteArray) -> ByteArray:
        h, w = rgb.shape[:2]
        pixels, triples, other = _scratch(rgb.shape)
        np.copyto(pixels, rgb)
        cv2.transform(pixels, self.rows[0], dst=triples)
        for rows in self.rows[1:]:
            cv2.max(triples, cv2.transform(pixels, rows, dst=other), dst=triples)
        scores = cv2.extractChannel(triples, 0)
        for channel in (1, 2):
            cv2.max(scores, cv2.extractChannel(triples, channel), dst=scores)
        low_byte = scores.astype(np.int32).astype(np.uint8)
        return _bytes(cv2.LUT(low_byte, self.lut)).reshape(h, w)


_SCRATCH = threading.local()
_Buffers = TypeVar("_Buffers")


def _kept(kind: str, shape: tuple[int, ...], make: Callable[[], _Buffers]) -> _Buffers:
    """``make()``'s buffers for frames of ``shape``, kept per thread and ``kind``, one frame
    size at a time: allocating a frame's fresh images (230 kB each for a 3-channel float
    image at 160x120) costs the allocator more than the arithmetic on them, as their pages go
    back to the system after every frame."""
    buffers: dict[tuple[int, ...], _Buffers] = _SCRATCH.__dict__.setdefault(kind, {})
    if shape not in buffers:
        buffers.clear()
        buffers[shape] = make()
    return buffers[shape]


def _scratch(shape: tuple[int, ...]) -> tuple[NDArray[np.float32], ...]:
    """Three float32 images of ``shape`` for the classifier (`_kept`)."""
    return _kept("classifier", shape, lambda: tuple(np.empty(shape, np.float32)
                                                    for _ in range(3)))


@dataclass(frozen=True, eq=False)
class _ColourTable:
    """A palette's label for every one of the 2**24 colours (16 MB), so that labelling a
    frame is one lookup per pixel: a colour table, as robot-soccer vision on the NAO has long
    segmented. It is filled by the palette's own `_Classifier`, 65,536 colours at a time
    (about 0.1 s, once per palette), so its labels are the classifier's bit for bit. A pixel's
    index is its bytes R, G, B, 0 read as one little-endian uint32 (on any machine),
    R + 256 G + 65536 B."""

    labels: ByteArray  # (2**24,)

    @classmethod
    def of(cls, classify: _Classifier) -> _ColourTable:
        labels = np.empty(1 << 24, np.uint8)
        plane = np.empty((256, 256, 3), np.uint8)  # [G, R]: one blue level's colours
        plane[:, :, 0] = np.arange(256, dtype=np.uint8)
        plane[:, :, 1] = np.arange(256, dtype=np.uint8)[:, None]
        for blue in range(256):
            plane[:, :, 2] = blue
            labels[blue << 16:(blue + 1) << 16] = classify(plane).reshape(-1)
        return cls(_frozen(labels))

    def __call__(self, rgb: ByteArray) -> ByteArray:
        h, w = rgb.shape[:2]
        rgba, index = _table_scratch((h, w))
        cv2.cvtColor(rgb, cv2.COLOR_RGB2RGBA, dst=rgba)  # alpha 255: masked off below
        np.bitwise_and(rgba.view("<u4").reshape(h, w), _RGB_BITS, out=index)
        return self.labels.take(index)


_RGB_BITS = np.uint32(0xFFFFFF)


def _table_scratch(shape: tuple[int, int]) -> tuple[ByteArray, NDArray[np.uint32]]:
    """A (H, W, 4) uint8 image and a (H, W) uint32 index for the colour table (`_kept`)."""
    return _kept("table", shape, lambda: (np.empty((*shape, 4), np.uint8),
                                          np.empty(shape, np.uint32)))


@functools.lru_cache(maxsize=2)
def _colour_table(prototypes: tuple[Prototype, ...]) -> _ColourTable:
    return _ColourTable.of(_classifier(prototypes))


def segment(rgb: ByteArray, prototypes: Sequence[Prototype]) -> ByteArray:
    """Label each pixel by its nearest prototype (squared Euclidean distance in RGB, §2.3)."""
    return _classifier(tuple(prototypes))(_check_image(rgb, 3, "an RGB image"))


@functools.lru_cache(maxsize=16)
def _classifier(prototypes: tuple[Prototype, ...]) -> _Classifier:
    return _Classifier.of(prototypes)  # compiling a palette costs about a fifth of a frame


def mode_filter(labels: ByteArray, size: int = 5) -> ByteArray:
    """Majority label in each size x size window (§2.3), mirrored at the image border.

    Ties go to the label listed first in LABELS (obstacle, danger, free, target, unknown):
    the cautious reading wins.
    """
    return _mode_filter(_check_labels(labels), _check_odd(size, "mode_filter.size"))


def _mode_filter(labels: ByteArray, size: int) -> ByteArray:
    if size == 1:
        return labels.copy()
    if size <= _PACKED_SIZE:
        return _packed_mode(labels, size)
    depth = cv2.CV_16U if size <= 255 else cv2.CV_32S  # holds size * size votes
    out = np.zeros(labels.shape, np.uint8)
    best = None
    for k in range(len(LABELS)):  # in LABELS order; only a strictly larger vote takes over
        votes = cv2.boxFilter((labels == k).view(np.uint8), depth, (size, size),
                              normalize=False, borderType=cv2.BORDER_REFLECT_101)
        if best is None:
            best = votes
            continue
        np.copyto(out, k, where=votes > best)
        np.maximum(best, votes, out=best)
    return out


_PACKED_SIZE = 5  # up to 5x5 windows, every tally of votes fits a table of 26**4 labels


def _packed_mode(labels: ByteArray, size: int) -> ByteArray:
    """The mode filter as one box filter: label k < UNKNOWN weighs base**k, so a window's sum
    spells its votes in base ``size * size + 1`` (unknown gets the rest), and a table maps
    each sum to the winning label. The weights fit uint16 and the sums int32, exactly."""
    weights, table = _mode_table(size)
    sums = cv2.boxFilter(cv2.LUT(labels, weights), cv2.CV_32S, (size, size), normalize=False,
                         borderType=cv2.BORDER_REFLECT_101)
    return table.take(np.asarray(sums, dtype=np.int32))


@functools.lru_cache(maxsize=4)
def _mode_table(size: int) -> tuple[NDArray[np.uint16], ByteArray]:
    """(256,) uint16 weight of each label byte and the label of every base-(n + 1) tally."""
    votes = size * size
    base = votes + 1
    weights = np.zeros(256, np.uint16)
    weights[:UNKNOWN] = base ** np.arange(UNKNOWN)
    tallies = np.arange(base ** UNKNOWN) // base ** np.arange(UNKNOWN)[:, None] % base
    counts = np.vstack([tallies, votes - tallies.sum(axis=0)])  # (LABELS, sums)
    table = np.argmax(counts, axis=0).astype(np.uint8)  # the first of equal maxima
    return _frozen(weights), _frozen(table)


def dilate(labels: ByteArray, iterations: int,
           classes: Sequence[str] = ("obstacle",)) -> ByteArray:
    """Grow the pixels of ``classes`` by ``iterations`` pixels (§2.4), never over target pixels.

    Equal to ``iterations`` 3x3 dilations (the authors' 10 at 160x120) done as one square
    dilation. Obstacle may grow over danger; danger never grows over obstacle.
    """
    labels = _check_labels(labels)
    if not is_int(iterations) or iterations < 0:
        raise VisionError(f"expansion.iterations: expected an integer >= 0, found {iterations!r}")
    for name in classes:
        if name not in ("obstacle", "danger"):
            raise VisionError(f"dilate: can grow obstacle or danger, found {name!r}")
    return _dilate(labels, iterations, tuple(classes))


def _dilate(labels: ByteArray, iterations: int, classes: tuple[str, ...]) -> ByteArray:
    """`dilate` in byte operations (OpenCV's comparisons cost a third of a lookup table's):
    eroding "not k" gives 0 within ``iterations`` of a pixel of class k (dilating k,
    inverted); OR-ing in 255 where the label may not become k (k or below, or the target)
    and k elsewhere leaves k just where k grows, 255 elsewhere, and the minimum with the
    labels writes it (a label k grows over is above k)."""
    if iterations == 0 or not classes:
        return labels.copy()
    square = _square(iterations)
    target = CLASSES.index("target")
    kept = _compare(labels, target, cv2.CMP_EQ)  # 255 on the target
    out = labels
    for k in sorted({CLASSES.index(name) for name in classes}, reverse=True):
        outside = cv2.erode(_compare(labels, k, cv2.CMP_NE), square)  # 0 near a k pixel
        stays = cv2.bitwise_or(_compare(labels, k, cv2.CMP_LE), kept)
        written = _bytes(cv2.bitwise_or(outside, stays))
        if k:
            np.bitwise_or(written, k, out=written)
        out = _bytes(cv2.min(out, written))
    return out


def _compare(image: ByteArray, value: int, op: int) -> ByteArray:
    """255 where ``image op value`` holds, else 0 (OpenCV's stubs take only arrays there)."""
    return _bytes(cv2.compare(image, value, op))  # type: ignore[call-overload]


@functools.lru_cache(maxsize=8)
def _square(iterations: int) -> ByteArray:
    """The one square element equal to ``iterations`` 3x3 dilations."""
    return _frozen(_bytes(cv2.getStructuringElement(cv2.MORPH_RECT, (2 * iterations + 1,) * 2)))


def view_grid(labels: ByteArray, bounds: CellBounds, expansion: int = 0) -> ViewGrid:
    """Per cell, the fraction of pixels of each class (§3); unknown pixels are left out.

    A cell without any classified pixel counts as 100% obstacle: what cannot be seen is unsafe.
    ``expansion`` is the pixels ``dilate`` grew obstacles by, which the grid records as a
    share of the width (planners take it off where they measure an edge).
    """
    labels = _check_labels(labels)
    if labels.shape != (bounds.height, bounds.width):
        raise VisionError(f"view_grid: labels of shape {labels.shape} do not fit cells for "
                          f"{bounds.width}x{bounds.height} pixels")
    return _view_grid(labels, bounds, expansion)


def _view_grid(labels: ByteArray, bounds: CellBounds, expansion: int) -> ViewGrid:
    bins = SHAPE[0] * SHAPE[1] * len(LABELS)
    codes = cv2.add(_cell_codes(bounds), labels)  # 5 * cell + label
    counts = cv2.calcHist([codes], [0], None, [bins], [0, bins]).reshape(*SHAPE, len(LABELS))
    counts = counts[:, :, :UNKNOWN].transpose(2, 0, 1).astype(np.float64)
    classified = counts.sum(axis=0)
    fractions = counts / np.maximum(classified, 1)
    fractions[0][classified == 0] = 1.0
    return ViewGrid(fractions, expansion / bounds.width)


@functools.lru_cache(maxsize=16)
def _cell_codes(bounds: CellBounds) -> ByteArray:
    """5 * (the pixel's cell, numbered row by row), as uint8 (H, W)."""
    rows = np.repeat(np.arange(SHAPE[0]) * SHAPE[1], [b - a for a, b in bounds.rows])
    cols = np.repeat(np.arange(SHAPE[1]), [b - a for a, b in bounds.cols])
    return _frozen((len(LABELS) * (rows[:, None] + cols[None, :])).astype(np.uint8))


# ---------------------------------------------------------------- the pipeline


@dataclass(frozen=True, eq=False)
class VisionStages:
    """Every intermediate image of one frame, at the working resolution, for visualisation."""

    rgb: ByteArray
    blurred: ByteArray
    labels: ByteArray
    filtered: ByteArray
    expanded: ByteArray
    grid: ViewGrid


@dataclass(frozen=True)
class VisionPipeline:
    """Camera frame -> ViewGrid with one VisionConfig (by default the packaged vision.yaml)."""

    config: VisionConfig = field(default_factory=load_vision_config)

    def __post_init__(self) -> None:
        if not isinstance(self.config, VisionConfig):
            raise VisionError(f"VisionPipeline: expected a VisionConfig, "
                              f"got {type(self.config).__name__}")
        _classifier(self.config.prototypes)  # a bad palette is refused here, not per frame

    def __getstate__(self) -> dict[str, object]:
        # a pickled pipeline (sent to a worker) leaves its 16 MB colour table behind
        return {k: v for k, v in self.__dict__.items() if k != "_classify"}

    @functools.cached_property
    def _classify(self) -> _ColourTable:
        """The palette's colour table, filled on the first frame (segment's labels exactly)."""
        return _colour_table(self.config.prototypes)

    def process(self, frame: ByteArray) -> ViewGrid:
        """The view grid of one YUYV frame (H, W, 2)."""
        return self.process_stages(frame).grid

    def process_stages(self, frame: ByteArray) -> VisionStages:
        """All stages of one frame; frames wider than the working width are reduced first."""
        cfg = self.config
        frame = _check_frame(frame)
        if cfg.working_width is not None:
            frame = shrink(frame, cfg.working_width)
        h, w = frame.shape[:2]
        if h < 5 or w < 5:
            raise VisionError(f"expected a frame of at least 5x5 pixels at the working "
                              f"resolution, got {w}x{h}")
        # the configuration was checked when it was made: the stages run unchecked
        rgb = _decode(frame, cfg.decoder)
        blurred = _low_pass(rgb, cfg.blur_ksize)
        labels = self._classify(blurred)
        filtered = _mode_filter(labels, cfg.mode_size)
        grown = cfg.dilation_at(w)
        expanded = _dilate(filtered, grown, cfg.dilate_classes)
        return VisionStages(rgb, blurred, labels, filtered, expanded,
                            _view_grid(expanded, cell_bounds(w, h), grown))
