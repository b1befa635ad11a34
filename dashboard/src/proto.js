'use strict';
// The furrow contract, loaded at run time from proto/furrow/v1 (the one home of every field name):
// the gRPC stubs, and the schema the pages read (outputs, operating-point axes, states) so that no
// list of columns is copied into the dashboard.
const path = require('node:path');
const grpc = require('@grpc/grpc-js');
const protoLoader = require('@grpc/proto-loader');

const PROTO_DIR = path.resolve(__dirname, '..', '..', 'proto');
const FILES = ['furrow/v1/study_service.proto', 'furrow/v1/dataset_service.proto'];

// int64 as strings (no precision lost on seeds and steps), enums by name (what the pages show).
const LOAD_OPTIONS = { keepCase: true, longs: String, enums: String, defaults: true, oneofs: true,
                       includeDirs: [PROTO_DIR] };

function load(protoDir = PROTO_DIR) {
  const def = protoLoader.loadSync(FILES, { ...LOAD_OPTIONS, includeDirs: [protoDir] });
  const pkg = grpc.loadPackageDefinition(def).furrow.v1;
  return { def, pkg, schema: schemaOf(def) };
}

// Units from a field name's suffix: the contract's convention ("Names carry units", results.proto;
// "Units are SI unless a field name says otherwise", spec.proto). Longest suffix first.
const UNIT_SUFFIXES = [
  ['_kg_m3', 'kg/m³'], ['_rad_s', 'rad/s'], ['_kg_m2', 'kg m²'], ['_m_s', 'm/s'], ['_m2', 'm²'],
  ['_nm', 'N m'], ['_deg', '°'], ['_rpm', 'rpm'], ['_pa', 'Pa'], ['_mm', 'mm'], ['_n', 'N'],
  ['_m', 'm'], ['_s', 's'],
];
function unitOf(name) {
  for (const [suffix, unit] of UNIT_SUFFIXES) if (name.endsWith(suffix)) return unit;
  return '';
}

function fieldsOf(def, type) {
  const t = def[`furrow.v1.${type}`];
  if (!t || !t.type) throw new Error(`proto: no message furrow.v1.${type} in ${FILES.join(', ')}`);
  return t.type.field;
}
function enumValues(def, type) {
  return def[`furrow.v1.${type}`].type.value.map((v) => v.name);
}

// What the pages need to know about the contract.
//  outputs: the measured outputs of a run, in the proto's order. RunSummary lists them first: the
//    Stat fields (mean with a block-average standard error: the error bars) and the scalar
//    measurements, up to its first integer field (`particles`), after which come the run's size,
//    cost and provenance. A new measurement added in that block shows up here by itself.
//  axes: the operating point's fields (what a sweep varies), and the soil's numeric fields (what a
//    calibration varies).
function schemaOf(def) {
  const summary = fieldsOf(def, 'RunSummary');
  const outputs = [];
  for (const f of summary) {
    if (f.type === 'TYPE_MESSAGE' && f.typeName === 'Stat') {
      outputs.push({ name: f.name, unit: unitOf(f.name), stat: true });
    } else if (f.type === 'TYPE_DOUBLE' && f.label !== 'LABEL_REPEATED') {
      outputs.push({ name: f.name, unit: unitOf(f.name), stat: false });
    } else {
      break;
    }
  }
  const numeric = (f) => f.type === 'TYPE_DOUBLE' && f.label !== 'LABEL_REPEATED';
  const axes = fieldsOf(def, 'OperatingPoint').filter(numeric)
    .map((f) => ({ name: f.name, path: ['point', f.name], unit: unitOf(f.name) }));
  const soilAxes = fieldsOf(def, 'Soil').filter(numeric)
    .map((f) => ({ name: `soil.${f.name}`, path: ['soil', f.name], unit: unitOf(f.name) }));
  const sampleFields = fieldsOf(def, 'HistorySample').filter((f) => f.type === 'TYPE_DOUBLE')
    .map((f) => ({ name: f.name, unit: unitOf(f.name) }));
  return {
    outputs,
    axes: axes.concat(soilAxes),
    sampleFields,
    studyStates: enumValues(def, 'StudyState'),
    runStates: enumValues(def, 'RunState'),
    studyKinds: enumValues(def, 'StudyKind'),
    fidelities: enumValues(def, 'Fidelity'),
  };
}

module.exports = { load, unitOf, PROTO_DIR };
