title: a file without its study key
rig: {arm_length_m: 0.21}
