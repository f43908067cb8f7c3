"""APPLD: adaptive planner parameter learning from demonstration."""
