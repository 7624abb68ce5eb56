"""Files → model types: arm configs (YAML, URDF), with located errors."""
