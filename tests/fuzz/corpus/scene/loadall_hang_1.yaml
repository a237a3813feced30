{voxel_size": 0.5, "keys": [{"shape": "sphere", "center": [0, 0, 0], "radiusXXXXXXXXXXXXXXXXXXXXXX": 5}]}
,XXXXXXXXXXXXXXXXXXXXXXXX": 5}]}
