"""The C++ library seen from Python: the cffi binding of ``appld.h`` (:mod:`.binding`) and
thin wrappers of its handles: planners, worlds and scans (:mod:`.planning`), the simulator
and its closed loop (:mod:`.simulator`), and the deployment's adaptive planner
(:mod:`.deploy`)."""
