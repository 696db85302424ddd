"""The crash dataset: Algorithm 1, segmentation and labels, collection in the simulator and through
LeRobot's record loop, the dataset card and the Hub.

Importing this package is cheap; import the modules you need (``features``, ``labels``,
``algorithm1``, ``collect``, ``label``, ``card``, ``push``, ``record``).
"""
