"""The mjxwalk robot link, version 1: two fixed-size little-endian UDP datagrams.

Sensor packet, robot -> controller (60 bytes):
  magic b"MJXS" | version u8 = 1 | flags u8 (bit 0: robot in safe mode, bit 1: fallen) | reserved u16 |
  seq u32 (increments by 1 per robot tick) | t f64 (robot clock, s) | q 4 x f32 (rad) |
  dq 4 x f32 (rad/s) | contact u8 (bit 0 left sole, bit 1 right) | pad 3 bytes | crc32 u32
Command packet, controller -> robot (40 bytes):
  magic b"MJXC" | version u8 = 1 | flags u8 (bit 0: safe command) | reserved u16 |
  seq u32 (the sensor seq this answers) | t f64 (controller clock, s) | tau 4 x f32 (N m, joint
  side, joint order L-HIP, L-KNEE, R-HIP, R-KNEE) | crc32 u32
crc32 (zlib) covers every byte before it. A receiver drops packets of the wrong size, magic,
version or checksum, and sensor packets whose seq is not newer than the last one accepted.
"""

import struct
import zlib

import numpy as np

VERSION = 1
SENSOR_MAGIC, COMMAND_MAGIC = b"MJXS", b"MJXC"
_SENSOR = struct.Struct("<4sBBHId4f4fB3x")
_COMMAND = struct.Struct("<4sBBHId4f")
SENSOR_SIZE = _SENSOR.size + 4
COMMAND_SIZE = _COMMAND.size + 4
FLAG_SAFE = 1  # command: safe output; sensor: the robot is in safe mode
FLAG_FALLEN = 2  # sensor: the robot detected a fall (a simulator knows; a real robot may not)


class PacketError(ValueError):
  """A datagram that is not a valid packet; the message says why."""


def _seal(body: bytes) -> bytes:
  return body + struct.pack("<I", zlib.crc32(body))


def _open(data: bytes, size: int, magic: bytes, what: str) -> bytes:
  if len(data) != size:
    raise PacketError(f"{what}: {len(data)} bytes, expected {size}")
  body, (crc,) = data[:-4], struct.unpack("<I", data[-4:])
  if zlib.crc32(body) != crc:
    raise PacketError(f"{what}: bad checksum")
  if body[:4] != magic:
    raise PacketError(f"{what}: bad magic {body[:4]!r}")
  if body[4] != VERSION:
    raise PacketError(f"{what}: version {body[4]}, expected {VERSION}")
  return body


def pack_sensors(seq: int, t: float, q, dq, contact, flags: int = 0) -> bytes:
  bits = int(bool(contact[0])) | (int(bool(contact[1])) << 1)
  return _seal(
    _SENSOR.pack(SENSOR_MAGIC, VERSION, flags, 0, seq & 0xFFFFFFFF, t, *map(float, q), *map(float, dq), bits)
  )


def unpack_sensors(data: bytes):
  """(seq, t, q (4,), dq (4,), contact (2,) bool, flags)."""
  v = _SENSOR.unpack(_open(data, SENSOR_SIZE, SENSOR_MAGIC, "sensor packet"))
  seq, t, bits = v[4], v[5], v[14]
  q, dq = np.array(v[6:10], np.float32), np.array(v[10:14], np.float32)
  if not (np.all(np.isfinite(q)) and np.all(np.isfinite(dq)) and np.isfinite(t)):
    raise PacketError("sensor packet: non-finite value")
  return seq, t, q, dq, np.array([bits & 1, bits & 2], bool), v[2]


def pack_command(seq: int, t: float, tau, safe: bool = False) -> bytes:
  return _seal(
    _COMMAND.pack(COMMAND_MAGIC, VERSION, FLAG_SAFE if safe else 0, 0, seq & 0xFFFFFFFF, t, *map(float, tau))
  )


def unpack_command(data: bytes):
  """(seq, t, tau (4,), safe)."""
  v = _COMMAND.unpack(_open(data, COMMAND_SIZE, COMMAND_MAGIC, "command packet"))
  tau = np.array(v[6:10], np.float64)
  if not np.all(np.isfinite(tau)):
    raise PacketError("command packet: non-finite torque")
  return v[4], v[5], tau, bool(v[2] & FLAG_SAFE)
