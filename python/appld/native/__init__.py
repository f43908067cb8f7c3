"""The C++ library seen from Python: the cffi binding of ``appld.h`` (:mod:`.binding`) and
thin wrappers of its handles: planners, worlds and scans (:mod:`.planning`), the simulator
and its closed loop (:mod:`.simulator`), the deployment's adaptive planner (:mod:`.deploy`),
and a demonstration's occupancy grid (:mod:`.occupancy`); :mod:`.demo` hands a
demonstration's arrays to C."""
