"""The part of the Open Dynamics Engine's C API the ODE physics uses, through ctypes. ROS-free.

ODE is Gazebo classic's physics engine; Debian packages it as ``libode8`` (0.16, double precision; Debian 13
names the package ``libode8t64``: the library is the same ``libode.so.8``). Debian's ``python3-pyode`` is not
used: it is built without triangle meshes (the worlds are meshes) and its contact-mode constants are an older
ODE's (its ``ContactSlip1`` is 0.16's ``dContactMotionN``). Structures and constants below are 0.16's
``ode/contact.h``, ``ode/common.h`` and ``ode/objects.h`` for ``dReal`` = double.
"""
import ctypes
import ctypes.util
from typing import Optional

REAL = ctypes.c_double   # dReal
VECTOR3 = REAL * 4
QUATERNION = REAL * 4   # w, x, y, z
POINTER = ctypes.c_void_p

# dContact.surface.mode bits (ode/contact.h)
CONTACT_MU2 = 0x001
CONTACT_FDIR1 = 0x002
CONTACT_BOUNCE = 0x004
CONTACT_SOFT_ERP = 0x008
CONTACT_SOFT_CFM = 0x010
CONTACT_MOTION1 = 0x020   # the surface moves at motion1 m/s along fdir1 (a track's belt)
CONTACT_SLIP1 = 0x100
CONTACT_SLIP2 = 0x200
CONTACT_APPROX1 = 0x7000   # the friction pyramid: each direction's bound is mu x the normal force

# joint parameters (ode/common.h D_ALL_PARAM_NAMES)
PARAM_VEL = 2
PARAM_FMAX = 5


class SurfaceParameters(ctypes.Structure):
    _fields_ = [("mode", ctypes.c_int), ("mu", REAL), ("mu2", REAL), ("rho", REAL), ("rho2", REAL),
                ("rhoN", REAL), ("bounce", REAL), ("bounce_vel", REAL), ("soft_erp", REAL),
                ("soft_cfm", REAL), ("motion1", REAL), ("motion2", REAL), ("motionN", REAL),
                ("slip1", REAL), ("slip2", REAL)]


class ContactGeom(ctypes.Structure):
    _fields_ = [("pos", VECTOR3), ("normal", VECTOR3), ("depth", REAL), ("g1", POINTER), ("g2", POINTER),
                ("side1", ctypes.c_int), ("side2", ctypes.c_int)]


class Contact(ctypes.Structure):
    _fields_ = [("surface", SurfaceParameters), ("geom", ContactGeom), ("fdir1", VECTOR3)]


class Mass(ctypes.Structure):
    _fields_ = [("mass", REAL), ("c", VECTOR3), ("I", REAL * 12)]


# name: (result type, argument types)
_SIGNATURES = {
    "dInitODE": (None, []),
    "dRandSetSeed": (None, [ctypes.c_ulong]),
    "dWorldCreate": (POINTER, []),
    "dWorldDestroy": (None, [POINTER]),
    "dWorldSetGravity": (None, [POINTER, REAL, REAL, REAL]),
    "dWorldSetERP": (None, [POINTER, REAL]),
    "dWorldSetCFM": (None, [POINTER, REAL]),
    "dWorldSetQuickStepNumIterations": (None, [POINTER, ctypes.c_int]),
    "dWorldSetQuickStepW": (None, [POINTER, REAL]),
    "dWorldSetContactMaxCorrectingVel": (None, [POINTER, REAL]),
    "dWorldSetContactSurfaceLayer": (None, [POINTER, REAL]),
    "dWorldQuickStep": (ctypes.c_int, [POINTER, REAL]),
    "dBodyCreate": (POINTER, [POINTER]),
    "dBodySetMass": (None, [POINTER, ctypes.POINTER(Mass)]),
    "dMassSetParameters": (None, [ctypes.POINTER(Mass), REAL, REAL, REAL, REAL, REAL, REAL, REAL, REAL,
                                  REAL, REAL]),
    "dBodySetPosition": (None, [POINTER, REAL, REAL, REAL]),
    "dBodySetQuaternion": (None, [POINTER, QUATERNION]),
    "dBodySetLinearVel": (None, [POINTER, REAL, REAL, REAL]),
    "dBodySetAngularVel": (None, [POINTER, REAL, REAL, REAL]),
    "dBodyGetPosition": (ctypes.POINTER(REAL), [POINTER]),
    "dBodyGetQuaternion": (ctypes.POINTER(REAL), [POINTER]),
    "dBodyGetRotation": (ctypes.POINTER(REAL), [POINTER]),
    "dBodyGetLinearVel": (ctypes.POINTER(REAL), [POINTER]),
    "dBodyGetAngularVel": (ctypes.POINTER(REAL), [POINTER]),
    "dCreateBox": (POINTER, [POINTER, REAL, REAL, REAL]),
    "dCreateSphere": (POINTER, [POINTER, REAL]),
    "dCreateCylinder": (POINTER, [POINTER, REAL, REAL]),
    "dCreatePlane": (POINTER, [POINTER, REAL, REAL, REAL, REAL]),
    "dCreateRay": (POINTER, [POINTER, REAL]),
    "dGeomRaySet": (None, [POINTER, REAL, REAL, REAL, REAL, REAL, REAL]),
    "dGeomSetBody": (None, [POINTER, POINTER]),
    "dGeomSetOffsetPosition": (None, [POINTER, REAL, REAL, REAL]),
    "dGeomSetOffsetQuaternion": (None, [POINTER, QUATERNION]),
    "dGeomGetRotation": (ctypes.POINTER(REAL), [POINTER]),
    "dGeomDestroy": (None, [POINTER]),
    "dGeomTriMeshDataCreate": (POINTER, []),
    "dGeomTriMeshDataDestroy": (None, [POINTER]),
    "dGeomTriMeshDataBuildDouble": (None, [POINTER, POINTER, ctypes.c_int, ctypes.c_int, POINTER, ctypes.c_int,
                                           ctypes.c_int]),
    "dCreateTriMesh": (POINTER, [POINTER, POINTER, POINTER, POINTER, POINTER]),
    "dCollide": (ctypes.c_int, [POINTER, POINTER, ctypes.c_int, ctypes.POINTER(ContactGeom), ctypes.c_int]),
    "dJointCreateHinge": (POINTER, [POINTER, POINTER]),
    "dJointCreateContact": (POINTER, [POINTER, POINTER, ctypes.POINTER(Contact)]),
    "dJointAttach": (None, [POINTER, POINTER, POINTER]),
    "dJointSetHingeAnchor": (None, [POINTER, REAL, REAL, REAL]),
    "dJointSetHingeAxis": (None, [POINTER, REAL, REAL, REAL]),
    "dJointSetHingeParam": (None, [POINTER, ctypes.c_int, REAL]),
    "dJointGetHingeAngleRate": (REAL, [POINTER]),
    "dJointGroupCreate": (POINTER, [ctypes.c_int]),
    "dJointGroupEmpty": (None, [POINTER]),
    "dJointGroupDestroy": (None, [POINTER]),
}

_LIBRARY: Optional[ctypes.CDLL] = None


class OdeUnavailableError(RuntimeError):
    """libode.so.8 is not installed (``apt-get install libode8``)."""


def library() -> ctypes.CDLL:
    """libode, loaded and initialised once, its functions typed; OdeUnavailableError if it is missing or is not a
    double-precision build."""
    global _LIBRARY
    if _LIBRARY is None:
        name = ctypes.util.find_library("ode") or "libode.so.8"
        try:
            lib = ctypes.CDLL(name)
        except OSError:
            raise OdeUnavailableError("the ODE physics needs libode ({} not found): apt-get install libode8 "
                                      "(Debian 13: libode8t64)".format(name)) from None
        lib.dGetConfiguration.restype = ctypes.c_char_p
        configuration = lib.dGetConfiguration().decode()
        if "ODE_double_precision" not in configuration.split():
            raise OdeUnavailableError("{} is a single-precision ODE ({}); the ODE physics needs a double-precision "
                                      "build".format(name, configuration))
        for function, (result, arguments) in _SIGNATURES.items():
            handle = getattr(lib, function)
            handle.restype, handle.argtypes = result, arguments
        lib.dInitODE()
        _LIBRARY = lib
    return _LIBRARY
