"""Hardware adapter: the same jitted controller tick by tick against a robot."""
