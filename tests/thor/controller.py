"""A stand-in for ``ai2thor.controller.Controller`` (no Unity build can be downloaded here): it
keeps an agent in a 4 m × 4 m room and answers each action with a real ``ai2thor.server.Event``
built from metadata shaped as AI2-THOR 5's (the keys its metadata schema requires, the units it
uses: metres, degrees, ``cameraHorizon`` positive looking down, ``fov`` vertical)."""

from __future__ import annotations

import math

import numpy as np
from ai2thor.server import Event

ROOM_HALF_M = 2.0
EYE_M = 1.5759992599487305  # the default agent's camera height in iTHOR rooms
OBJECTS = [  # (objectType, objectId, centre, size, yaw, parent)
    ("Sofa", "Sofa|-01.20|+00.01|+01.50", (-1.2, 0.42, 1.5), (1.9, 0.82, 0.9), 180.0, None),
    ("Television", "Television|+01.80|+01.10|+00.00", (1.8, 1.1, 0.0), (0.1, 0.7, 1.2), 270.0, "TVStand|+01.85|+00.00|+00.00"),
    ("TVStand", "TVStand|+01.85|+00.00|+00.00", (1.85, 0.3, 0.0), (0.4, 0.6, 1.4), 270.0, None),
]


def _xyz(x, y, z):
    return {"x": float(x), "y": float(y), "z": float(z)}


def _object(kind, oid, c, s, yaw, parent):
    corners = [[c[0] + dx * s[0] / 2, c[1] + dy * s[1] / 2, c[2] + dz * s[2] / 2]
               for dx in (-1, 1) for dy in (-1, 1) for dz in (-1, 1)]
    return {"name": f"{kind}_1", "objectId": oid, "objectType": kind, "position": _xyz(c[0], c[1] - s[1] / 2, c[2]),
            "rotation": _xyz(0, yaw, 0), "visible": False, "obstructed": False, "receptacle": kind == "TVStand",
            "toggleable": kind == "Television", "isToggled": False, "breakable": kind == "Television",
            "isBroken": False, "canFillWithLiquid": False, "fillLiquid": None, "isFilledWithLiquid": False,
            "dirtyable": False, "isDirty": False, "canBeUsedUp": False, "isUsedUp": False, "cookable": False,
            "isCooked": False, "ObjectTemperature": "RoomTemp", "isHeatSource": False, "isColdSource": False,
            "sliceable": False, "isSliced": False, "openable": False, "isOpen": False, "pickupable": False,
            "isPickedUp": False, "moveable": False, "mass": 0.0, "salientMaterials": ["Fabric"],
            "receptacleObjectIds": None, "distance": 2.0, "parentReceptacles": [parent] if parent else None,
            "isMoving": False, "objectOrientedBoundingBox": None,
            "axisAlignedBoundingBox": {"cornerPoints": corners, "center": _xyz(*c), "size": _xyz(*s)}}


class RecordedController:
    """``step(action=..., **args)``, ``reset(scene)``, ``stop()``, as the real controller; every
    call is kept in ``calls``."""

    def __init__(self, scene, width, height, hfov_deg, depth):
        self.scene, self.width, self.height, self.depth = scene, width, height, depth
        self.vfov = math.degrees(2 * math.atan(math.tan(math.radians(hfov_deg) / 2) * height / width))
        self.calls: list[tuple[str, dict]] = []
        self.stopped = False
        self._spawn()

    def _spawn(self):
        self.x, self.z, self.yaw, self.horizon, self.steps = -0.25, -1.0, 0.0, 0.0, 0

    def reset(self, scene=None, **params):
        self.calls.append(("reset", {"scene": scene, **params}))
        self._spawn()
        return self._event("Initialize", True, "")

    def step(self, action=None, **args):
        self.calls.append((action, args))
        ok, error = True, ""
        if action in ("MoveAhead", "MoveBack", "MoveLeft", "MoveRight"):
            m = args.get("moveMagnitude", 0.25)
            heading = self.yaw + {"MoveAhead": 0, "MoveBack": 180, "MoveLeft": -90, "MoveRight": 90}[action]
            x = self.x + m * math.sin(math.radians(heading))
            z = self.z + m * math.cos(math.radians(heading))
            if max(abs(x), abs(z)) > ROOM_HALF_M - 0.2:
                ok, error = False, f"{action} is blocked by Wall|+02.00|..."
            else:
                self.x, self.z = x, z
        elif action in ("RotateRight", "RotateLeft"):
            self.yaw = (self.yaw + (1 if action == "RotateRight" else -1) * args.get("degrees", 90)) % 360
        elif action in ("LookUp", "LookDown"):
            horizon = self.horizon + (-1 if action == "LookUp" else 1) * args.get("degrees", 30)
            if -30 <= horizon <= 60:
                self.horizon = horizon
            else:
                ok, error = False, "can't look beyond the camera's limits"
        elif action != "Pass":
            ok, error = False, f"Invalid action: {action}"
        self.steps += 1
        return self._event(action, ok, error)

    def _event(self, action, ok, error):
        metadata = {
            "objects": [_object(*o) for o in OBJECTS], "isSceneAtRest": True,
            "agent": {"name": "agent", "position": _xyz(self.x, 0.9009997, self.z), "rotation": _xyz(0, self.yaw, 0),
                      "cameraHorizon": self.horizon, "isStanding": True, "inHighFrictionArea": False},
            "heldObjectPose": {"position": _xyz(0, 0, 0), "rotation": _xyz(0, 0, 0), "localPosition": _xyz(0, 0, 0),
                               "localRotation": _xyz(0, 0, 0)},
            "fov": self.vfov, "cameraPosition": _xyz(self.x, EYE_M, self.z), "cameraOrthSize": 1.5,
            "thirdPartyCameras": [], "collided": not ok and action.startswith("Move"), "collidedObjects": [],
            "inventoryObjects": [], "sceneName": self.scene, "lastAction": action, "errorMessage": error,
            "errorCode": None, "lastActionSuccess": ok, "screenWidth": self.width, "screenHeight": self.height,
            "agentId": 0, "colors": None, "colorBounds": None, "flatSurfacesOnGrid": [], "distances": [],
            "normals": [], "isOpenableGrid": [], "segmentedObjectIds": [], "objectIdsInBox": [],
            "actionIntReturn": 0, "actionFloatReturn": 0.0, "actionStringsReturn": [], "actionFloatsReturn": [],
            "actionVector3sReturn": [], "visibleRange": None, "actionReturn": None, "currentTime": 0.0,
            "sceneBounds": {"cornerPoints": [], "center": _xyz(0, 1.25, 0), "size": _xyz(4, 2.5, 4)},
        }
        event = Event(metadata)
        # what add_image / add_image_depth would have decoded from Unity's buffers
        shade = np.uint8(int(self.yaw) % 256)
        event.frame = np.full((self.height, self.width, 3), shade, np.uint8)
        event.depth_frame = np.full((self.height, self.width), 2.5, np.float32) if self.depth else None
        return event

    def stop(self):
        self.stopped = True
