# Vision pipeline of the NAO robot: camera frame (YUV422) -> 5x5 view grid (docs/vision.md).
# A file passed to load_vision_config() may set only some keys; the rest keep these values.

decoder:
  # paper: the paper's eq. 1 (analog YUV); bt601: OpenCV's studio-range BT.601 decoder.
  method: paper

resolution:
  # Frames wider than this are area-averaged down to it before decoding (aspect kept);
  # 160 is the authors' QQVGA, where every pixel-sized parameter below is defined.
  # null processes every frame at its full size.
  working_width: 160

low_pass:
  # Gaussian kernel side (odd; 1 = no filter). Paper §2.2; the authors' code had none.
  ksize: 3

segmentation:
  # Nearest prototype by squared RGB distance (authors' code: the 8 RGB-cube corners).
  # class: obstacle | danger | free | target | unknown (unknown pixels are not counted).
  # offset pushes a prototype outward from the cube's centre, so it wins less often
  # (96 for white and black in the authors' danger-space code). Exact ties go to the
  # prototype listed first. The arena: free floor green, obstacles red, danger yellow,
  # target blue.
  prototypes:
    red:     {rgb: [255, 0, 0],     class: obstacle}
    yellow:  {rgb: [255, 255, 0],   class: danger}
    green:   {rgb: [0, 255, 0],     class: free}
    cyan:    {rgb: [0, 255, 255],   class: free}
    blue:    {rgb: [0, 0, 255],     class: target}
    magenta: {rgb: [255, 0, 255],   class: unknown}
    white:   {rgb: [255, 255, 255], class: unknown, offset: 96}
    black:   {rgb: [0, 0, 0],       class: unknown, offset: 96}

mode_filter:
  # Majority vote in a size x size window (odd), paper §2.3; the authors used 5x5.
  size: 5

expansion:
  # Obstacles grow by this many pixels at 160 px wide (scaled with the working width):
  # the authors' ten 3x3 dilations, paper §2.4. Target pixels are never overwritten.
  iterations: 10
  # Grow danger by the same amount (the paper's suggested fix for its Fig. 17).
  dilate_danger: false
