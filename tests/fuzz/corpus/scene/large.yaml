description: >
  Benchmark scene: 144 keys (a coiled soft tube of ellipsoids, with
  superellipsoid and cylinder knobs and negative dimples), about 100 units across.
magic: 0.5
voxel_size: 0.25
keys:
  - {shape: superellipsoid, center: [34, 4, 0], axes: [5, 5, 8], n: 2, rotate: [-5.348, -0, 0], color: [0.85, 0.45, 0.35]}
  - {shape: superellipsoid, center: [33.42, 4.541, 5.731], axes: [5.071, 5.071, 8.114], n: 2, rotate: [-5.363, -9.73, 0], color: [0.8464, 0.4585, 0.3545]}
  - {shape: superellipsoid, center: [31.89, 5.081, 11.27], axes: [5.277, 5.277, 8.444], n: 2, rotate: [-5.377, -19.46, 0], color: [0.8428, 0.467, 0.359]}
  - {shape: superellipsoid, center: [29.45, 5.622, 16.45], axes: [5.595, 5.595, 8.951], n: 2, rotate: [-5.391, -29.19, 0], color: [0.8392, 0.4754, 0.3635]}
  - {shape: superellipsoid, center: [26.17, 6.162, 21.13], axes: [5.987, 5.987, 9.579], n: 2, rotate: [-5.405, -38.92, 0], color: [0.8356, 0.4839, 0.368]}
  - {shape: superellipsoid, center: [22.17, 6.703, 25.18], axes: [6.409, 6.409, 10.25], n: 2, rotate: [-5.42, -48.65, 0], color: [0.832, 0.4923, 0.3725]}
  - {shape: superellipsoid, center: [17.54, 7.243, 28.49], axes: [6.813, 6.813, 10.9], n: 2, rotate: [-5.434, -58.38, 0], color: [0.8284, 0.5007, 0.377]}
  - {shape: superellipsoid, center: [12.44, 7.784, 30.96], axes: [7.152, 7.152, 11.44], n: 2, rotate: [-5.449, -68.11, 0], color: [0.8248, 0.509, 0.3815]}
  - {shape: superellipsoid, center: [7.011, 8.324, 32.53], axes: [7.389, 7.389, 11.82], n: 2, rotate: [-5.464, -77.84, 0], color: [0.8212, 0.5173, 0.386]}
  - {shape: superellipsoid, center: [1.409, 8.865, 33.16], axes: [7.495, 7.495, 11.99], n: 2, rotate: [-5.478, -87.57, 0], color: [0.8176, 0.5256, 0.3905]}
  - {shape: superellipsoid, center: [-4.204, 9.405, 32.83], axes: [7.46, 7.46, 11.94], n: 2, rotate: [-5.493, -97.3, 0], color: [0.814, 0.5338, 0.395]}
  - {shape: superellipsoid, center: [-9.666, 9.946, 31.56], axes: [7.286, 7.286, 11.66], n: 2, rotate: [-5.508, -107, 0], color: [0.8104, 0.5419, 0.3995]}
  - {shape: superellipsoid, center: [-14.82, 10.49, 29.39], axes: [6.993, 6.993, 11.19], n: 2, rotate: [-5.523, -116.8, 0], color: [0.8068, 0.5499, 0.4041]}
  - {shape: superellipsoid, center: [-19.52, 11.03, 26.39], axes: [6.616, 6.616, 10.59], n: 2, rotate: [-5.538, -126.5, 0], color: [0.8032, 0.5579, 0.4086]}
  - {shape: superellipsoid, center: [-23.64, 11.57, 22.65], axes: [6.197, 6.197, 9.915], n: 2, rotate: [-5.553, -136.2, 0], color: [0.7995, 0.5658, 0.4131]}
  - {shape: superellipsoid, center: [-27.05, 12.11, 18.28], axes: [5.784, 5.784, 9.254], n: 2, rotate: [-5.568, -145.9, 0], color: [0.7959, 0.5736, 0.4176]}
  - {shape: superellipsoid, center: [-29.67, 12.65, 13.41], axes: [5.424, 5.424, 8.679], n: 2, rotate: [-5.584, -155.7, 0], color: [0.7923, 0.5813, 0.4221]}
  - {shape: superellipsoid, center: [-31.42, 13.19, 8.181], axes: [5.159, 5.159, 8.254], n: 2, rotate: [-5.599, -165.4, 0], color: [0.7887, 0.5888, 0.4266]}
  - {shape: superellipsoid, center: [-32.26, 13.73, 2.746], axes: [5.018, 5.018, 8.029], n: 2, rotate: [-5.615, -175.1, 0], color: [0.7851, 0.5963, 0.4311]}
  - {shape: superellipsoid, center: [-32.17, 14.27, -2.738], axes: [5.018, 5.018, 8.029], n: 2, rotate: [-5.63, 175.1, 0], color: [0.7815, 0.6037, 0.4356]}
  - {shape: superellipsoid, center: [-31.16, 14.81, -8.113], axes: [5.159, 5.159, 8.254], n: 2, rotate: [-5.646, 165.4, 0], color: [0.7779, 0.6109, 0.4401]}
  - {shape: superellipsoid, center: [-29.26, 15.35, -13.23], axes: [5.424, 5.424, 8.679], n: 2, rotate: [-5.662, 155.7, 0], color: [0.7743, 0.618, 0.4446]}
  - {shape: superellipsoid, center: [-26.53, 15.89, -17.93], axes: [5.784, 5.784, 9.254], n: 2, rotate: [-5.677, 145.9, 0], color: [0.7707, 0.625, 0.4491]}
  - {shape: superellipsoid, center: [-23.05, 16.43, -22.09], axes: [6.197, 6.197, 9.915], n: 2, rotate: [-5.693, 136.2, 0], color: [0.7671, 0.6318, 0.4536]}
  - {shape: superellipsoid, center: [-18.93, 16.97, -25.6], axes: [6.616, 6.616, 10.59], n: 2, rotate: [-5.709, 126.5, 0], color: [0.7635, 0.6385, 0.4581]}
  - {shape: superellipsoid, center: [-14.29, 17.51, -28.35], axes: [6.993, 6.993, 11.19], n: 2, rotate: [-5.725, 116.8, 0], color: [0.7599, 0.645, 0.4626]}
  - {shape: superellipsoid, center: [-9.27, 18.05, -30.27], axes: [7.286, 7.286, 11.66], n: 2, rotate: [-5.742, 107, 0], color: [0.7563, 0.6514, 0.4671]}
  - {shape: superellipsoid, center: [-4.01, 18.59, -31.31], axes: [7.46, 7.46, 11.94], n: 2, rotate: [-5.758, 97.3, 0], color: [0.7527, 0.6576, 0.4716]}
  - {shape: superellipsoid, center: [1.336, 19.14, -31.45], axes: [7.495, 7.495, 11.99], n: 2, rotate: [-5.774, 87.57, 0], color: [0.7491, 0.6636, 0.4761]}
  - {shape: superellipsoid, center: [6.613, 19.68, -30.68], axes: [7.389, 7.389, 11.82], n: 2, rotate: [-5.791, 77.84, 0], color: [0.7455, 0.6695, 0.4806]}
  - {shape: superellipsoid, center: [11.67, 20.22, -29.04], axes: [7.152, 7.152, 11.44], n: 2, rotate: [-5.807, 68.11, 0], color: [0.7419, 0.6752, 0.4851]}
  - {shape: superellipsoid, center: [16.36, 20.76, -26.57], axes: [6.813, 6.813, 10.9], n: 2, rotate: [-5.824, 58.38, 0], color: [0.7383, 0.6807, 0.4896]}
  - {shape: superellipsoid, center: [20.56, 21.3, -23.36], axes: [6.409, 6.409, 10.25], n: 2, rotate: [-5.841, 48.65, 0], color: [0.7347, 0.6861, 0.4941]}
  - {shape: superellipsoid, center: [24.14, 21.84, -19.49], axes: [5.987, 5.987, 9.579], n: 2, rotate: [-5.858, 38.92, 0], color: [0.7311, 0.6912, 0.4986]}
  - {shape: superellipsoid, center: [27.01, 22.38, -15.09], axes: [5.595, 5.595, 8.951], n: 2, rotate: [-5.874, 29.19, 0], color: [0.7275, 0.6962, 0.5032]}
  - {shape: superellipsoid, center: [29.08, 22.92, -10.28], axes: [5.277, 5.277, 8.444], n: 2, rotate: [-5.892, 19.46, 0], color: [0.7239, 0.7009, 0.5077]}
  - {shape: superellipsoid, center: [30.31, 23.46, -5.198], axes: [5.071, 5.071, 8.114], n: 2, rotate: [-5.909, 9.73, 0], color: [0.7203, 0.7055, 0.5122]}
  - {shape: superellipsoid, center: [30.67, 24, -7.511e-15], axes: [5, 5, 8], n: 2, rotate: [-5.926, 1.403e-14, 0], color: [0.7167, 0.7098, 0.5167]}
  - {shape: superellipsoid, center: [30.14, 24.54, 5.167], axes: [5.071, 5.071, 8.114], n: 2, rotate: [-5.943, -9.73, 0], color: [0.7131, 0.7139, 0.5212]}
  - {shape: superellipsoid, center: [28.75, 25.08, 10.16], axes: [5.277, 5.277, 8.444], n: 2, rotate: [-5.961, -19.46, 0], color: [0.7095, 0.7179, 0.5257]}
  - {shape: superellipsoid, center: [26.54, 25.62, 14.82], axes: [5.595, 5.595, 8.951], n: 2, rotate: [-5.978, -29.19, 0], color: [0.7059, 0.7216, 0.5302]}
  - {shape: superellipsoid, center: [23.58, 26.16, 19.04], axes: [5.987, 5.987, 9.579], n: 2, rotate: [-5.996, -38.92, 0], color: [0.7023, 0.7251, 0.5347]}
  - {shape: superellipsoid, center: [19.96, 26.7, 22.68], axes: [6.409, 6.409, 10.25], n: 2, rotate: [-6.014, -48.65, 0], color: [0.6986, 0.7284, 0.5392]}
  - {shape: superellipsoid, center: [15.8, 27.24, 25.65], axes: [6.813, 6.813, 10.9], n: 2, rotate: [-6.031, -58.38, 0], color: [0.695, 0.7314, 0.5437]}
  - {shape: superellipsoid, center: [11.2, 27.78, 27.87], axes: [7.152, 7.152, 11.44], n: 2, rotate: [-6.049, -68.11, 0], color: [0.6914, 0.7342, 0.5482]}
  - {shape: superellipsoid, center: [6.309, 28.32, 29.27], axes: [7.389, 7.389, 11.82], n: 2, rotate: [-6.067, -77.84, 0], color: [0.6878, 0.7369, 0.5527]}
  - {shape: superellipsoid, center: [1.267, 28.86, 29.83], axes: [7.495, 7.495, 11.99], n: 2, rotate: [-6.086, -87.57, 0], color: [0.6842, 0.7392, 0.5572]}
  - {shape: superellipsoid, center: [-3.781, 29.41, 29.52], axes: [7.46, 7.46, 11.94], n: 2, rotate: [-6.104, -97.3, 0], color: [0.6806, 0.7414, 0.5617]}
  - {shape: superellipsoid, center: [-8.69, 29.95, 28.37], axes: [7.286, 7.286, 11.66], n: 2, rotate: [-6.122, -107, 0], color: [0.677, 0.7433, 0.5662]}
  - {shape: superellipsoid, center: [-13.32, 30.49, 26.42], axes: [6.993, 6.993, 11.19], n: 2, rotate: [-6.141, -116.8, 0], color: [0.6734, 0.7449, 0.5707]}
  - {shape: superellipsoid, center: [-17.54, 31.03, 23.71], axes: [6.616, 6.616, 10.59], n: 2, rotate: [-6.159, -126.5, 0], color: [0.6698, 0.7464, 0.5752]}
  - {shape: superellipsoid, center: [-21.23, 31.57, 20.35], axes: [6.197, 6.197, 9.915], n: 2, rotate: [-6.178, -136.2, 0], color: [0.6662, 0.7476, 0.5797]}
  - {shape: superellipsoid, center: [-24.29, 32.11, 16.42], axes: [5.784, 5.784, 9.254], n: 2, rotate: [-6.197, -145.9, 0], color: [0.6626, 0.7485, 0.5842]}
  - {shape: superellipsoid, center: [-26.63, 32.65, 12.04], axes: [5.424, 5.424, 8.679], n: 2, rotate: [-6.216, -155.7, 0], color: [0.659, 0.7492, 0.5887]}
  - {shape: superellipsoid, center: [-28.2, 33.19, 7.341], axes: [5.159, 5.159, 8.254], n: 2, rotate: [-6.235, -165.4, 0], color: [0.6554, 0.7497, 0.5932]}
  - {shape: superellipsoid, center: [-28.94, 33.73, 2.463], axes: [5.018, 5.018, 8.029], n: 2, rotate: [-6.254, -175.1, 0], color: [0.6518, 0.75, 0.5977]}
  - {shape: superellipsoid, center: [-28.85, 34.27, -2.456], axes: [5.018, 5.018, 8.029], n: 2, rotate: [-6.273, 175.1, 0], color: [0.6482, 0.75, 0.6023]}
  - {shape: superellipsoid, center: [-27.93, 34.81, -7.273], axes: [5.159, 5.159, 8.254], n: 2, rotate: [-6.293, 165.4, 0], color: [0.6446, 0.7497, 0.6068]}
  - {shape: superellipsoid, center: [-26.22, 35.35, -11.85], axes: [5.424, 5.424, 8.679], n: 2, rotate: [-6.312, 155.7, 0], color: [0.641, 0.7492, 0.6113]}
  - {shape: superellipsoid, center: [-23.77, 35.89, -16.06], axes: [5.784, 5.784, 9.254], n: 2, rotate: [-6.332, 145.9, 0], color: [0.6374, 0.7485, 0.6158]}
  - {shape: superellipsoid, center: [-20.64, 36.43, -19.79], axes: [6.197, 6.197, 9.915], n: 2, rotate: [-6.352, 136.2, 0], color: [0.6338, 0.7476, 0.6203]}
  - {shape: superellipsoid, center: [-16.95, 36.97, -22.92], axes: [6.616, 6.616, 10.59], n: 2, rotate: [-6.372, 126.5, 0], color: [0.6302, 0.7464, 0.6248]}
  - {shape: superellipsoid, center: [-12.79, 37.51, -25.37], axes: [6.993, 6.993, 11.19], n: 2, rotate: [-6.392, 116.8, 0], color: [0.6266, 0.7449, 0.6293]}
  - {shape: superellipsoid, center: [-8.294, 38.05, -27.08], axes: [7.286, 7.286, 11.66], n: 2, rotate: [-6.412, 107, 0], color: [0.623, 0.7433, 0.6338]}
  - {shape: superellipsoid, center: [-3.586, 38.59, -28.01], axes: [7.46, 7.46, 11.94], n: 2, rotate: [-6.432, 97.3, 0], color: [0.6194, 0.7414, 0.6383]}
  - {shape: superellipsoid, center: [1.194, 39.14, -28.12], axes: [7.495, 7.495, 11.99], n: 2, rotate: [-6.453, 87.57, 0], color: [0.6158, 0.7392, 0.6428]}
  - {shape: superellipsoid, center: [5.91, 39.68, -27.42], axes: [7.389, 7.389, 11.82], n: 2, rotate: [-6.473, 77.84, 0], color: [0.6122, 0.7369, 0.6473]}
  - {shape: superellipsoid, center: [10.43, 40.22, -25.95], axes: [7.152, 7.152, 11.44], n: 2, rotate: [-6.494, 68.11, 0], color: [0.6086, 0.7342, 0.6518]}
  - {shape: superellipsoid, center: [14.61, 40.76, -23.74], axes: [6.813, 6.813, 10.9], n: 2, rotate: [-6.515, 58.38, 0], color: [0.605, 0.7314, 0.6563]}
  - {shape: superellipsoid, center: [18.36, 41.3, -20.86], axes: [6.409, 6.409, 10.25], n: 2, rotate: [-6.536, 48.65, 0], color: [0.6014, 0.7284, 0.6608]}
  - {shape: superellipsoid, center: [21.55, 41.84, -17.4], axes: [5.987, 5.987, 9.579], n: 2, rotate: [-6.557, 38.92, 0], color: [0.5977, 0.7251, 0.6653]}
  - {shape: superellipsoid, center: [24.1, 42.38, -13.46], axes: [5.595, 5.595, 8.951], n: 2, rotate: [-6.578, 29.19, 0], color: [0.5941, 0.7216, 0.6698]}
  - {shape: superellipsoid, center: [25.94, 42.92, -9.166], axes: [5.277, 5.277, 8.444], n: 2, rotate: [-6.599, 19.46, 0], color: [0.5905, 0.7179, 0.6743]}
  - {shape: superellipsoid, center: [27.03, 43.46, -4.635], axes: [5.071, 5.071, 8.114], n: 2, rotate: [-6.621, 9.73, 0], color: [0.5869, 0.7139, 0.6788]}
  - {shape: superellipsoid, center: [27.33, 44, -1.339e-14], axes: [5, 5, 8], n: 2, rotate: [-6.642, 2.807e-14, 0], color: [0.5833, 0.7098, 0.6833]}
  - {shape: superellipsoid, center: [26.85, 44.54, 4.604], axes: [5.071, 5.071, 8.114], n: 2, rotate: [-6.664, -9.73, 0], color: [0.5797, 0.7055, 0.6878]}
  - {shape: superellipsoid, center: [25.6, 45.08, 9.046], axes: [5.277, 5.277, 8.444], n: 2, rotate: [-6.686, -19.46, 0], color: [0.5761, 0.7009, 0.6923]}
  - {shape: superellipsoid, center: [23.63, 45.62, 13.2], axes: [5.595, 5.595, 8.951], n: 2, rotate: [-6.708, -29.19, 0], color: [0.5725, 0.6962, 0.6968]}
  - {shape: superellipsoid, center: [20.99, 46.16, 16.94], axes: [5.987, 5.987, 9.579], n: 2, rotate: [-6.73, -38.92, 0], color: [0.5689, 0.6912, 0.7014]}
  - {shape: superellipsoid, center: [17.76, 46.7, 20.18], axes: [6.409, 6.409, 10.25], n: 2, rotate: [-6.753, -48.65, 0], color: [0.5653, 0.6861, 0.7059]}
  - {shape: superellipsoid, center: [14.05, 47.24, 22.81], axes: [6.813, 6.813, 10.9], n: 2, rotate: [-6.775, -58.38, 0], color: [0.5617, 0.6807, 0.7104]}
  - {shape: superellipsoid, center: [9.956, 47.78, 24.78], axes: [7.152, 7.152, 11.44], n: 2, rotate: [-6.798, -68.11, 0], color: [0.5581, 0.6752, 0.7149]}
  - {shape: superellipsoid, center: [5.607, 48.32, 26.02], axes: [7.389, 7.389, 11.82], n: 2, rotate: [-6.821, -77.84, 0], color: [0.5545, 0.6695, 0.7194]}
  - {shape: superellipsoid, center: [1.126, 48.86, 26.5], axes: [7.495, 7.495, 11.99], n: 2, rotate: [-6.844, -87.57, 0], color: [0.5509, 0.6636, 0.7239]}
  - {shape: superellipsoid, center: [-3.357, 49.41, 26.22], axes: [7.46, 7.46, 11.94], n: 2, rotate: [-6.867, -97.3, 0], color: [0.5473, 0.6576, 0.7284]}
  - {shape: superellipsoid, center: [-7.714, 49.95, 25.19], axes: [7.286, 7.286, 11.66], n: 2, rotate: [-6.89, -107, 0], color: [0.5437, 0.6514, 0.7329]}
  - {shape: superellipsoid, center: [-11.82, 50.49, 23.44], axes: [6.993, 6.993, 11.19], n: 2, rotate: [-6.913, -116.8, 0], color: [0.5401, 0.645, 0.7374]}
  - {shape: superellipsoid, center: [-15.56, 51.03, 21.03], axes: [6.616, 6.616, 10.59], n: 2, rotate: [-6.937, -126.5, 0], color: [0.5365, 0.6385, 0.7419]}
  - {shape: superellipsoid, center: [-18.82, 51.57, 18.04], axes: [6.197, 6.197, 9.915], n: 2, rotate: [-6.961, -136.2, 0], color: [0.5329, 0.6318, 0.7464]}
  - {shape: superellipsoid, center: [-21.53, 52.11, 14.55], axes: [5.784, 5.784, 9.254], n: 2, rotate: [-6.985, -145.9, 0], color: [0.5293, 0.625, 0.7509]}
  - {shape: superellipsoid, center: [-23.59, 52.65, 10.66], axes: [5.424, 5.424, 8.679], n: 2, rotate: [-7.009, -155.7, 0], color: [0.5257, 0.618, 0.7554]}
  - {shape: superellipsoid, center: [-24.97, 53.19, 6.501], axes: [5.159, 5.159, 8.254], n: 2, rotate: [-7.033, -165.4, 0], color: [0.5221, 0.6109, 0.7599]}
  - {shape: superellipsoid, center: [-25.62, 53.73, 2.181], axes: [5.018, 5.018, 8.029], n: 2, rotate: [-7.057, -175.1, 0], color: [0.5185, 0.6037, 0.7644]}
  - {shape: superellipsoid, center: [-25.53, 54.27, -2.173], axes: [5.018, 5.018, 8.029], n: 2, rotate: [-7.082, 175.1, 0], color: [0.5149, 0.5963, 0.7689]}
  - {shape: superellipsoid, center: [-24.71, 54.81, -6.433], axes: [5.159, 5.159, 8.254], n: 2, rotate: [-7.107, 165.4, 0], color: [0.5113, 0.5888, 0.7734]}
  - {shape: superellipsoid, center: [-23.18, 55.35, -10.48], axes: [5.424, 5.424, 8.679], n: 2, rotate: [-7.131, 155.7, 0], color: [0.5077, 0.5813, 0.7779]}
  - {shape: superellipsoid, center: [-21, 55.89, -14.2], axes: [5.784, 5.784, 9.254], n: 2, rotate: [-7.157, 145.9, 0], color: [0.5041, 0.5736, 0.7824]}
  - {shape: superellipsoid, center: [-18.24, 56.43, -17.48], axes: [6.197, 6.197, 9.915], n: 2, rotate: [-7.182, 136.2, 0], color: [0.5005, 0.5658, 0.7869]}
  - {shape: superellipsoid, center: [-14.97, 56.97, -20.24], axes: [6.616, 6.616, 10.59], n: 2, rotate: [-7.207, 126.5, 0], color: [0.4968, 0.5579, 0.7914]}
  - {shape: superellipsoid, center: [-11.29, 57.51, -22.4], axes: [6.993, 6.993, 11.19], n: 2, rotate: [-7.233, 116.8, 0], color: [0.4932, 0.5499, 0.7959]}
  - {shape: superellipsoid, center: [-7.318, 58.05, -23.9], axes: [7.286, 7.286, 11.66], n: 2, rotate: [-7.259, 107, 0], color: [0.4896, 0.5419, 0.8005]}
  - {shape: superellipsoid, center: [-3.163, 58.59, -24.7], axes: [7.46, 7.46, 11.94], n: 2, rotate: [-7.285, 97.3, 0], color: [0.486, 0.5338, 0.805]}
  - {shape: superellipsoid, center: [1.053, 59.14, -24.79], axes: [7.495, 7.495, 11.99], n: 2, rotate: [-7.311, 87.57, 0], color: [0.4824, 0.5256, 0.8095]}
  - {shape: superellipsoid, center: [5.208, 59.68, -24.17], axes: [7.389, 7.389, 11.82], n: 2, rotate: [-7.337, 77.84, 0], color: [0.4788, 0.5173, 0.814]}
  - {shape: superellipsoid, center: [9.184, 60.22, -22.85], axes: [7.152, 7.152, 11.44], n: 2, rotate: [-7.364, 68.11, 0], color: [0.4752, 0.509, 0.8185]}
  - {shape: superellipsoid, center: [12.87, 60.76, -20.9], axes: [6.813, 6.813, 10.9], n: 2, rotate: [-7.39, 58.38, 0], color: [0.4716, 0.5007, 0.823]}
  - {shape: superellipsoid, center: [16.15, 61.3, -18.35], axes: [6.409, 6.409, 10.25], n: 2, rotate: [-7.417, 48.65, 0], color: [0.468, 0.4923, 0.8275]}
  - {shape: superellipsoid, center: [18.95, 61.84, -15.3], axes: [5.987, 5.987, 9.579], n: 2, rotate: [-7.444, 38.92, 0], color: [0.4644, 0.4839, 0.832]}
  - {shape: superellipsoid, center: [21.19, 62.38, -11.84], axes: [5.595, 5.595, 8.951], n: 2, rotate: [-7.472, 29.19, 0], color: [0.4608, 0.4754, 0.8365]}
  - {shape: superellipsoid, center: [22.8, 62.92, -8.055], axes: [5.277, 5.277, 8.444], n: 2, rotate: [-7.499, 19.46, 0], color: [0.4572, 0.467, 0.841]}
  - {shape: superellipsoid, center: [23.74, 63.46, -4.071], axes: [5.071, 5.071, 8.114], n: 2, rotate: [-7.527, 9.73, 0], color: [0.4536, 0.4585, 0.8455]}
  - {shape: superellipsoid, center: [24, 64, -1.763e-14], axes: [5, 5, 8], n: 2, rotate: [-7.555, 4.21e-14, 0], color: [0.45, 0.45, 0.85]}
  - {shape: superellipsoid, center: [35.12, 5.622, 19.62], axes: [3.5, 3.5, 3.5], n: 4, kernel: wyvill, rotate: [0, -29.19, 0], color: [0.95, 0.8, 0.3]}
  - {shape: cylinder, center: [11.66, 8.054, 38.08], axes: [2.5, 2.5, 5], n: 2, rotate: [0, 17.03, 0], color: [0.3, 0.8, 0.6]}
  - {shape: sphere, center: [-17.75, 10.49, 35.2], radius: 4, sign: -1, color: [0.2, 0.2, 0.25]}
  - {shape: cylinder, center: [-36.78, 12.92, 13], axes: [2.5, 2.5, 5], n: 2, rotate: [0, -70.54, 0], color: [0.3, 0.8, 0.6]}
  - {shape: superellipsoid, center: [-35.18, 15.35, -15.9], axes: [3.5, 3.5, 3.5], n: 4, kernel: wyvill, rotate: [0, -204.3, 0], color: [0.95, 0.8, 0.3]}
  - {shape: sphere, center: [-14.24, 17.78, -35.45], radius: 4, sign: -1, color: [0.2, 0.2, 0.25]}
  - {shape: superellipsoid, center: [14.09, 20.22, -35.07], axes: [3.5, 3.5, 3.5], n: 4, kernel: wyvill, rotate: [0, -291.9, 0], color: [0.95, 0.8, 0.3]}
  - {shape: cylinder, center: [34.07, 22.65, -15.4], axes: [2.5, 2.5, 5], n: 2, rotate: [0, -245.7, 0], color: [0.3, 0.8, 0.6]}
  - {shape: sphere, center: [34.87, 25.08, 12.32], radius: 4, sign: -1, color: [0.2, 0.2, 0.25]}
  - {shape: cylinder, center: [16.47, 27.51, 32.66], axes: [2.5, 2.5, 5], n: 2, rotate: [0, -333.2, 0], color: [0.3, 0.8, 0.6]}
  - {shape: superellipsoid, center: [-10.59, 29.95, 34.59], axes: [3.5, 3.5, 3.5], n: 4, kernel: wyvill, rotate: [0, -467, 0], color: [0.95, 0.8, 0.3]}
  - {shape: sphere, center: [-31.23, 32.38, 17.44], radius: 4, sign: -1, color: [0.2, 0.2, 0.25]}
  - {shape: superellipsoid, center: [-34.22, 34.81, -8.911], axes: [3.5, 3.5, 3.5], n: 4, kernel: wyvill, rotate: [0, -554.6, 0], color: [0.95, 0.8, 0.3]}
  - {shape: cylinder, center: [-18.33, 37.24, -29.77], axes: [2.5, 2.5, 5], n: 2, rotate: [0, -508.4, 0], color: [0.3, 0.8, 0.6]}
  - {shape: sphere, center: [7.28, 39.68, -33.78], radius: 4, sign: -1, color: [0.2, 0.2, 0.25]}
  - {shape: cylinder, center: [28.29, 42.11, -19.12], axes: [2.5, 2.5, 5], n: 2, rotate: [0, -595.9, 0], color: [0.3, 0.8, 0.6]}
  - {shape: superellipsoid, center: [33.26, 44.54, 5.703], axes: [3.5, 3.5, 3.5], n: 4, kernel: wyvill, rotate: [0, -729.7, 0], color: [0.95, 0.8, 0.3]}
  - {shape: sphere, center: [19.82, 46.97, 26.8], radius: 4, sign: -1, color: [0.2, 0.2, 0.25]}
  - {shape: superellipsoid, center: [-4.183, 49.41, 32.67], axes: [3.5, 3.5, 3.5], n: 4, kernel: wyvill, rotate: [0, -817.3, 0], color: [0.95, 0.8, 0.3]}
  - {shape: cylinder, center: [-25.31, 51.84, 20.43], axes: [2.5, 2.5, 5], n: 2, rotate: [0, -771.1, 0], color: [0.3, 0.8, 0.6]}
  - {shape: sphere, center: [-32.01, 54.27, -2.724], radius: 4, sign: -1, color: [0.2, 0.2, 0.25]}
  - {shape: cylinder, center: [-20.95, 56.7, -23.81], axes: [2.5, 2.5, 5], n: 2, rotate: [0, -858.6, 0], color: [0.3, 0.8, 0.6]}
  - {shape: superellipsoid, center: [1.329, 59.14, -31.28], axes: [3.5, 3.5, 3.5], n: 4, kernel: wyvill, rotate: [0, -992.4, 0], color: [0.95, 0.8, 0.3]}
  - {shape: sphere, center: [22.31, 61.57, -21.38], radius: 4, sign: -1, color: [0.2, 0.2, 0.25]}
  - {shape: algebraic, center: [12, 2, 0], axes: [6, 4, 6], exponents: [2, 2, 2], color: [0.6, 0.6, 0.7]}
  - {shape: algebraic, center: [8.485, 2, 8.485], axes: [6, 4, 6], exponents: [2, 2, 2], color: [0.6, 0.6, 0.7]}
  - {shape: algebraic, center: [7.348e-16, 2, 12], axes: [6, 4, 6], exponents: [2, 2, 2], color: [0.6, 0.6, 0.7]}
  - {shape: algebraic, center: [-8.485, 2, 8.485], axes: [6, 4, 6], exponents: [2, 2, 2], color: [0.6, 0.6, 0.7]}
  - {shape: algebraic, center: [-12, 2, 1.47e-15], axes: [6, 4, 6], exponents: [2, 2, 2], color: [0.6, 0.6, 0.7]}
  - {shape: algebraic, center: [-8.485, 2, -8.485], axes: [6, 4, 6], exponents: [2, 2, 2], color: [0.6, 0.6, 0.7]}
  - {shape: algebraic, center: [-2.204e-15, 2, -12], axes: [6, 4, 6], exponents: [2, 2, 2], color: [0.6, 0.6, 0.7]}
  - {shape: algebraic, center: [8.485, 2, -8.485], axes: [6, 4, 6], exponents: [2, 2, 2], color: [0.6, 0.6, 0.7]}
camera:
  position: [110, 95, 150]
  look_at: [0, 30, 0]
  fov: 35
  resolution: [1280, 720]
lights:
  - direction: [-0.5, -1, -0.3]
    intensity: 0.8
  - position: [60, 120, 80]
    intensity: 5000  # point lights fall off as 1/d²
render:
  samples: 1
  shadows: true
ground: {height: 0}
