# ezlift::planner — OMPL integration (see the planner issue). Not built yet.
