"""Numerical studies: measured stability limits (and, later, the speed/accuracy trade)."""
