#!/usr/bin/env node
// tests/onboard/node/autopilot.js: a scripted PX4-like autopilot written with node-mavlink (an
// implementation act did not write), for act_onboard to fly against. It speaks only what a
// PX4 vehicle would, through node-mavlink's serializer and parser:
//   HEARTBEAT 1 Hz (quadrotor, PX4, custom mode POSCTL -> OFFBOARD when asked), SYS_STATUS and
//   EXTENDED_SYS_STATE 1 Hz, LOCAL_POSITION_NED / ATTITUDE at 4 Hz until SET_MESSAGE_INTERVAL
//   asks for more, HOME_POSITION on REQUEST_MESSAGE; COMMAND_ACK for every COMMAND_LONG;
//   DO_SET_MODE OFFBOARD refused (TEMPORARILY_REJECTED) unless setpoints came at > 2 Hz for 1 s;
//   in OFFBOARD the vehicle follows SET_POSITION_TARGET_LOCAL_NED positions with a 0.3 s lag;
//   no setpoint for 1 s (COM_OF_LOSS_T) -> AUTO.LOITER; NAV_LAND -> AUTO.LAND.
// It starts hovering 3 m above home in POSCTL, sends to 127.0.0.1:PORT (as PX4 SITL sends to
// the offboard port) and, after DURATION s, writes a JSON log of what it received.
//   node autopilot.js PORT DURATION LOG.json
'use strict';
const path = require('path');
const dgram = require('dgram');
const fs = require('fs');
const NODE = path.join(__dirname, '..', '..', 'mavlink', 'node', 'node_modules');
const { MavLinkProtocolV2, MavLinkPacketSplitter, MavLinkPacketParser, minimal, common } = require(path.join(NODE, 'node-mavlink'));

const [portArg, durationArg, logFile] = process.argv.slice(2);
const PORT = Number(portArg), DURATION = Number(durationArg);
const REGISTRY = { ...minimal.REGISTRY, ...common.REGISTRY };
const protocol = new MavLinkProtocolV2(1, 1);
const sock = dgram.createSocket('udp4');
const t0 = Date.now();
const now = () => (Date.now() - t0) / 1000;
let seq = 0;
let peer = { address: '127.0.0.1', port: PORT };

const OFFBOARD = 6, POSCTL = 3, AUTO = 4, LOITER = 3, LAND = 6;
const v = { main: POSCTL, sub: 0, pos: [0, 0, -3], target: [0, 0, -3], yaw: 0 };
const log = { setpoints: [], modes: [{ t: 0, main: POSCTL, sub: 0 }], commands: [], acks: [], parsed: 0, unknown: 0,
              intervals: {}, offboard_refusals: 0 };
const intervals = { 32: 0.25, 30: 0.25 };
const last = { 32: -1, 30: -1 };

function send(msg) {
  const buf = protocol.serialize(msg, seq);
  seq = (seq + 1) & 0xff;
  sock.send(buf, peer.port, peer.address);
}
function setMode(main, sub) {
  if (v.main === main && v.sub === sub) return;
  v.main = main;
  v.sub = sub;
  log.modes.push({ t: now(), main, sub });
  heartbeat();  // a mode change is announced at once
}
function heartbeat() {
  const h = new minimal.Heartbeat();
  h.type = 2;
  h.autopilot = 12;
  h.baseMode = 1 | 128;  // custom mode enabled, armed
  h.customMode = (v.main << 16) | (v.sub << 24);
  h.systemStatus = 4;
  h.mavlinkVersion = 3;
  send(h);
}
function recentRate() {
  const t = now();
  return log.setpoints.filter((s) => t - s.t <= 1.0).length;
}

const splitter = new MavLinkPacketSplitter();
const parser = splitter.pipe(new MavLinkPacketParser());
sock.on('message', (buf, rinfo) => {
  peer = { address: rinfo.address, port: rinfo.port };
  splitter.write(buf);
});
parser.on('data', (packet) => {
  const C = REGISTRY[packet.header.msgid];
  if (!C) { log.unknown++; return; }
  log.parsed++;
  const m = packet.protocol.data(packet.payload, C);
  if (C.MSG_NAME === 'SET_POSITION_TARGET_LOCAL_NED') {
    log.setpoints.push({ t: now(), x: m.x, y: m.y, z: m.z, mask: m.typeMask, frame: m.coordinateFrame, main: v.main });
    if (v.main === OFFBOARD) v.target = [m.x, m.y, m.z];
  } else if (C.MSG_NAME === 'COMMAND_LONG') {
    log.commands.push({ t: now(), command: m.command, p1: m._param1, p2: m._param2, p3: m._param3 });
    let result = 0;
    if (m.command === 511) { intervals[m._param1] = m._param2 > 0 ? m._param2 / 1e6 : 0.25; log.intervals[m._param1] = m._param2; }
    else if (m.command === 512 && m._param1 === 242) sendHome();
    else if (m.command === 176) {
      if (m._param2 === OFFBOARD && recentRate() <= 2) { result = 1; log.offboard_refusals++; }
      else setMode(m._param2, m._param3);
    } else if (m.command === 21) setMode(AUTO, LAND);
    const a = new common.CommandAck();
    a.command = m.command;
    a.result = result;
    a.targetSystem = packet.header.sysid;
    a.targetComponent = packet.header.compid;
    log.acks.push({ t: now(), command: m.command, result });
    send(a);
  }
});
function sendHome() {
  const h = new common.HomePosition();
  h.latitude = 473977420; h.longitude = 85455940; h.altitude = 488000;
  h.x = 0; h.y = 0; h.z = 0; h.q = [1, 0, 0, 0];
  send(h);
}

let lastTick = now(), lastHb = -1, lastSlow = -1;
const timer = setInterval(() => {
  const t = now(), dt = t - lastTick;
  lastTick = t;
  if (v.main === OFFBOARD) {
    const lastSp = log.setpoints.length ? log.setpoints[log.setpoints.length - 1].t : -1;
    if (t - lastSp > 1.0) { v.target = v.pos.slice(); setMode(AUTO, LOITER); }  // COM_OF_LOSS_T
  }
  if (v.main === AUTO && v.sub === LAND) v.target[2] = Math.min(0, v.target[2] + 0.5 * dt);
  const k = Math.min(1, dt / 0.3);
  for (let i = 0; i < 3; i++) v.pos[i] += k * (v.target[i] - v.pos[i]);
  if (t - lastHb >= 1.0) { heartbeat(); lastHb = t; }
  if (t - lastSlow >= 1.0) {
    lastSlow = t;
    const e = new common.ExtendedSysState(); e.vtolState = 0; e.landedState = v.pos[2] < -0.2 ? 2 : 1; send(e);
    const s = new common.SysStatus(); s.batteryRemaining = 90; s.voltageBattery = 16000; s.currentBattery = -1; send(s);
  }
  for (const id of [32, 30]) {
    if (intervals[id] > 0 && t - last[id] >= intervals[id] - 0.002) {
      last[id] = t;
      if (id === 32) {
        const p = new common.LocalPositionNed();
        p.timeBootMs = Math.round(t * 1000); p.x = v.pos[0]; p.y = v.pos[1]; p.z = v.pos[2]; p.vx = 0; p.vy = 0; p.vz = 0;
        send(p);
      } else {
        const a = new common.Attitude();
        a.timeBootMs = Math.round(t * 1000); a.roll = 0; a.pitch = 0; a.yaw = v.yaw; a.rollspeed = 0; a.pitchspeed = 0; a.yawspeed = 0;
        send(a);
      }
    }
  }
  if (t >= DURATION) {
    clearInterval(timer);
    fs.writeFileSync(logFile, JSON.stringify(log));
    sock.close();
    process.exit(0);
  }
}, 5);
sock.bind(0, '127.0.0.1', () => heartbeat());
