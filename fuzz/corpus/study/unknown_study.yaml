study: rig-1dog
