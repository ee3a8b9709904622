"""animate.py IN.gltf OUT.gltf — IN with its node "ball" turning half a turn about +Y and
sliding 0.2 along +X over one second (four LINEAR keys), seen with the shutter open over it,
so that gltfpack compresses rotation and translation keys too (make.sh)."""
import base64
import json
import math
import struct
import sys

d = json.load(open(sys.argv[1]))
times = [0.0, 0.33, 0.66, 1.0]
rots = []
for t in times:
    a = t * math.pi
    rots += [0.0, math.sin(a / 2), 0.0, math.cos(a / 2)]
trans = []
for t in times:
    trans += [0.2 * t, 0.0, 0.0]
blob = struct.pack('<4f', *times) + struct.pack('<16f', *rots) + struct.pack('<12f', *trans)
n = len(d['bufferViews'])
d['buffers'].append({'byteLength': len(blob), 'uri': 'data:application/octet-stream;base64,' + base64.b64encode(blob).decode()})
b = len(d['buffers']) - 1
d['bufferViews'] += [{'buffer': b, 'byteOffset': 0, 'byteLength': 16}, {'buffer': b, 'byteOffset': 16, 'byteLength': 64}, {'buffer': b, 'byteOffset': 80, 'byteLength': 48}]
na = len(d['accessors'])
d['accessors'] += [{'bufferView': n, 'componentType': 5126, 'count': 4, 'type': 'SCALAR', 'min': [0.0], 'max': [1.0]},
                   {'bufferView': n + 1, 'componentType': 5126, 'count': 4, 'type': 'VEC4'},
                   {'bufferView': n + 2, 'componentType': 5126, 'count': 4, 'type': 'VEC3'}]
ball = [i for i, x in enumerate(d['nodes']) if x.get('name') == 'ball'][0]
d['animations'] = [{'samplers': [{'input': na, 'output': na + 1}, {'input': na, 'output': na + 2}],
                    'channels': [{'sampler': 0, 'target': {'node': ball, 'path': 'rotation'}},
                                 {'sampler': 1, 'target': {'node': ball, 'path': 'translation'}}]}]
# The camera's shutter open over the motion (drt's extras, on the camera's node, which gltfpack
# -ke keeps), so that drt loads the keys.
for node in d['nodes']:
    if 'camera' in node:
        node['extras'] = {'drt': {'shutterOpen': 0.0, 'shutterClose': 1.0}}
json.dump(d, open(sys.argv[2], 'w'))
