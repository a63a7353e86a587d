"""The solver: materials packed once (``tables``), the time step as stages (``stepper``), the
run loop with output, checkpoints, signals and progress (``simulation``), and the energy
balance shared with the 1D grid code (``balance``).  docs/architecture.md draws the step."""
