"""Kinema from Python: rigs, posing (CPU and Vulkan GPU), inverse kinematics,
rendering and documents, with numpy arrays.

    import kinema
    rig = kinema.load("assets/default/figure.json")
    vertices = rig.pose(time=1.0)                  # (#V, 3) float64
    on_gpu = rig.pose(time=1.0, device="gpu")      # (#V, 3) float32, Vulkan compute

Every format the command line reads is read here; errors with a file raise
kinema.Error with its file, place and problem. docs/python.md has the rest.
"""
from ._kinema import Clip, Document, Error, Gpu, Rig, __version__, load

__all__ = ["Clip", "Document", "Error", "Gpu", "Rig", "__version__", "load"]

for _name in ("Clip", "Document", "Gpu", "Rig"):
    globals()[_name].__module__ = "kinema"
del _name
