'use strict';
// The furrow contract, loaded at run time from proto/furrow/v1 (the one home of every field name):
// the gRPC stubs, the contract's tables the pages read (public/js/contract.js: outputs,
// operating-point axes, states) so that no list of columns is copied into the dashboard.
const path = require('node:path');
const grpc = require('@grpc/grpc-js');
const protoLoader = require('@grpc/proto-loader');
const { schemaOf, unitOf } = require('../public/js/contract');

const PROTO_DIR = path.resolve(__dirname, '..', '..', 'proto');
const FILES = ['furrow/v1/study_service.proto', 'furrow/v1/dataset_service.proto'];

// int64 as strings (no precision lost on seeds and steps), enums by name (what the pages show).
const LOAD_OPTIONS = { keepCase: true, longs: String, enums: String, defaults: true, oneofs: true,
                       includeDirs: [PROTO_DIR] };

function load(protoDir = PROTO_DIR) {
  const def = protoLoader.loadSync(FILES, { ...LOAD_OPTIONS, includeDirs: [protoDir] });
  const pkg = grpc.loadPackageDefinition(def).furrow.v1;
  const contract = contractOf(def);
  return { def, pkg, contract, schema: schemaOf(contract) };
}

// The contract as the pages read it (public/js/contract.js): every message and enum of
// furrow.v1 by its name in the package, from proto-loader's definitions.
function contractOf(def) {
  const prefix = 'furrow.v1.';
  const contract = { messages: {}, enums: {} };
  for (const [key, d] of Object.entries(def)) {
    if (!key.startsWith(prefix) || !d.type) continue;
    const name = key.slice(prefix.length);
    if (d.type.field) {
      contract.messages[name] = d.type.field.map((f) => ({ name: f.name, type: f.type,
        message: f.type === 'TYPE_MESSAGE' ? String(f.typeName).split('.').pop() : '',
        repeated: f.label === 'LABEL_REPEATED' }));
    } else if (d.type.value) {
      contract.enums[name] = d.type.value.map((v) => v.name);
    }
  }
  return contract;
}

module.exports = { load, unitOf, PROTO_DIR };
