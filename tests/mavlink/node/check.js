#!/usr/bin/env node
// tests/mavlink/node/check.js: the node-mavlink side of test_mavlink_node (an implementation
// act did not write, pinned in package-lock.json). Text lines in, text lines out:
//
//   node check.js encode CASES OUT   CASES: "NAME seq sysid compid field=value ..." per line;
//                                    OUT: the frame node-mavlink serialises, in hex, per line
//   node check.js decode STREAM OUT  STREAM: raw bytes; OUT: per frame node-mavlink parses,
//                                    "NAME seq sysid compid len field=value ..."
//   node check.js enums OUT          OUT: "EnumName KEY value" for every entry of the enums act
//                                    mirrors (act's constants are checked against them)
//
// Values as tests/mavlink/mavlink_test_util.hpp writes them: integers in decimal, floats as the
// 8 hex digits of their IEEE bits, arrays comma-separated, char arrays as hex bytes.
// Works with Debian's node 18 and node 20 (CommonJS, no dependency beyond node-mavlink).
'use strict';
const fs = require('fs');
const { Readable } = require('stream');
const { MavLinkProtocolV2, MavLinkPacketSplitter, MavLinkPacketParser, minimal, common, ardupilotmega } = require('node-mavlink');

const REGISTRY = { ...minimal.REGISTRY, ...common.REGISTRY };
const BY_NAME = {};
for (const C of Object.values(REGISTRY)) BY_NAME[C.MSG_NAME] = C;

function floatFromHex(h) {
  const b = Buffer.alloc(4);
  b.writeUInt32LE(parseInt(h, 16) >>> 0, 0);
  return b.readFloatLE(0);
}
function floatToHex(f) {
  const b = Buffer.alloc(4);
  b.writeFloatLE(f, 0);
  return b.readUInt32LE(0).toString(16).padStart(8, '0');
}

function parseValue(field, text) {
  switch (field.type) {
    case 'float': return floatFromHex(text);
    case 'float[]': return text.split(',').map(floatFromHex);
    case 'char[]': {
      let s = '';
      for (let i = 0; i + 1 < text.length; i += 2) {
        const c = parseInt(text.substr(i, 2), 16);
        if (c === 0) break;
        s += String.fromCharCode(c);
      }
      return s;
    }
    case 'int64_t':
    case 'uint64_t': return BigInt(text);
    default:
      if (field.type.endsWith('[]')) throw new Error(`array type ${field.type} not handled`);
      return Number(text);
  }
}

function formatValue(field, value) {
  switch (field.type) {
    case 'float': return floatToHex(value);
    case 'float[]': return value.map(floatToHex).join(',');
    case 'char[]': {
      const b = Buffer.alloc(field.length);
      for (let i = 0; i < value.length && i < field.length; i++) b[i] = value.charCodeAt(i);
      return b.toString('hex');
    }
    default: return value.toString();
  }
}

function encode(casesFile, outFile) {
  const lines = fs.readFileSync(casesFile, 'utf8').split('\n').filter((l) => l.length > 0);
  const out = [];
  for (const line of lines) {
    const [name, seq, sysid, compid, ...tokens] = line.split(' ');
    const C = BY_NAME[name];
    if (!C) throw new Error(`node-mavlink does not know ${name}`);
    const msg = new C();
    for (const tok of tokens) {
      const eq = tok.indexOf('=');
      const source = tok.substr(0, eq);
      const field = C.FIELDS.find((f) => f.source === source);
      if (!field) throw new Error(`${name} has no field ${source} in node-mavlink`);
      msg[field.name] = parseValue(field, tok.substr(eq + 1));
    }
    const protocol = new MavLinkProtocolV2(Number(sysid), Number(compid));
    out.push(protocol.serialize(msg, Number(seq)).toString('hex'));
  }
  fs.writeFileSync(outFile, out.join('\n') + '\n');
}

function decode(streamFile, outFile) {
  const bytes = fs.readFileSync(streamFile);
  const out = [];
  const splitter = new MavLinkPacketSplitter();
  const reader = Readable.from([bytes]).pipe(splitter).pipe(new MavLinkPacketParser());
  reader.on('data', (packet) => {
    const C = REGISTRY[packet.header.msgid];
    if (!C) {
      out.push(`UNKNOWN ${packet.header.msgid}`);
      return;
    }
    const data = packet.protocol.data(packet.payload, C);
    const fields = C.FIELDS.map((f) => `${f.source}=${formatValue(f, data[f.name])}`);
    const h = packet.header;
    out.push([C.MSG_NAME, h.seq, h.sysid, h.compid, h.payloadLength, ...fields].join(' '));
  });
  reader.on('end', () => fs.writeFileSync(outFile, out.join('\n') + '\n'));
}

const ENUMS = ['MavCmd', 'MavResult', 'MavModeFlag', 'MavFrame', 'MavType', 'MavAutopilot', 'MavState',
  'MavLandedState', 'MavVtolState', 'MavSeverity', 'PositionTargetTypemask', 'GimbalManagerFlags',
  'GimbalDeviceFlags', 'GimbalDeviceErrorFlags', 'MavComponent', 'CopterMode'];

function enums(outFile) {
  const all = { ...minimal, ...common, CopterMode: ardupilotmega.CopterMode };  // ArduCopter's custom_mode
  const out = [];
  for (const name of ENUMS) {
    const E = all[name];
    if (!E) throw new Error(`node-mavlink has no enum ${name}`);
    for (const [key, value] of Object.entries(E)) if (typeof value === 'number') out.push(`${name} ${key} ${value}`);
  }
  fs.writeFileSync(outFile, out.join('\n') + '\n');
}

const [mode, input, output] = process.argv.slice(2);
if (mode === 'encode') encode(input, output);
else if (mode === 'decode') decode(input, output);
else if (mode === 'enums') enums(input);
else {
  process.stderr.write('usage: node check.js encode CASES OUT | decode STREAM OUT | enums OUT\n');
  process.exit(2);
}
