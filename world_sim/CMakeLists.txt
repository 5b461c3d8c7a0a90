# world_sim: the Fast DDS runtime (issue 4)
