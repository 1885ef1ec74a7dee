# camera_30hz (paper_l2_gain_a with a 1 kHz controller and a 30 Hz camera one frame, 33 ms, late)
# with the camera made real: every frame is rendered by MuJoCo's offscreen renderer from the
# end-effector and the target found in its pixels (docs/vision.md). `--set camera.source=model`
# gives its twin on the model camera, of the same image size. Every other key is camera_30hz's.
base: camera_30hz.yaml    # relative to this file
name: vision_30hz
camera:
  source: rendered        # frames rendered and detected; model: the image f of (4)
  image_size: [640, 480]  # px (the rendered camera's default, given so that the model twin has it too)
