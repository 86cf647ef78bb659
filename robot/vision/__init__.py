"""The camera pipeline: a YUV422 frame to the 5x5 view grid (`pipeline`), with its settings
(`config`, the packaged ``vision.yaml``). The pipeline's public names are re-exported here."""

from .pipeline import (
    AUTHORS_WIDTH,
    DECODERS,
    LABELS,
    UNKNOWN,
    CellBounds,
    Prototype,
    VisionConfig,
    VisionError,
    VisionPipeline,
    VisionStages,
    cell_bounds,
    dilate,
    load_vision_config,
    low_pass,
    mode_filter,
    rgb_to_yuyv,
    segment,
    shrink,
    view_grid,
    yuyv_to_rgb,
)

__all__ = [
    "AUTHORS_WIDTH", "DECODERS", "LABELS", "UNKNOWN", "CellBounds", "Prototype", "VisionConfig",
    "VisionError", "VisionPipeline", "VisionStages", "cell_bounds", "dilate", "load_vision_config",
    "low_pass", "mode_filter", "rgb_to_yuyv", "segment", "shrink", "view_grid", "yuyv_to_rgb",
]
