# launcher: the Fast DDS runtime (issue 4)
