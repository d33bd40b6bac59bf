"""dqlesson."""
