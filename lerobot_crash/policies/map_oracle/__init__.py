"""`--policy.type=map_oracle`: importing this package registers it with LeRobot."""

from .configuration_map_oracle import MapOracleConfig
from .modeling_map_oracle import MapOraclePolicy
from .processor_map_oracle import make_map_oracle_pre_post_processors

__all__ = ["MapOracleConfig", "MapOraclePolicy", "make_map_oracle_pre_post_processors"]
