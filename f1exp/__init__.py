"""f1exp: DreamerV3 agents racing an F1TENTH car from LiDAR."""
