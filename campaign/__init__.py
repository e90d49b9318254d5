"""FogMwd survey campaigns: a grid of FMU runs scheduled on Dask, results in Parquet.

`python -m campaign run GRID.toml --out DIR`, `python -m campaign summary DIR`; see README.md here.
"""
