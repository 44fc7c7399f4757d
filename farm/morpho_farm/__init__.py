"""Morpho on render farms: submit, follow and assemble Slurm jobs (docs/FARM.md)."""
