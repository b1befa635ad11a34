'use strict';
// A thin promise wrapper over the furrow StudyService and DatasetService. Every call carries the
// visitor's token: the server alone decides what that token may see (docs/service.md, "Tokens,
// roles and ownership"), the dashboard never widens or narrows it.
const fs = require('node:fs');
const grpc = require('@grpc/grpc-js');

const DEADLINE_MS = 15000;

class FurrowClient {
  constructor(pkg, address, { tlsCaFile } = {}) {
    const creds = tlsCaFile
      ? grpc.credentials.createSsl(fs.readFileSync(tlsCaFile))
      : grpc.credentials.createInsecure();
    // Results of a big study approach gRPC's 4 MB default; the server pages GetResults at 1000 runs.
    const options = { 'grpc.max_receive_message_length': 64 * 1024 * 1024 };
    this.studies = new pkg.StudyService(address, creds, options);
    this.datasets = new pkg.DatasetService(address, creds, options);
    this.address = address;
  }

  static metadata(token) {
    const md = new grpc.Metadata();
    if (token) md.set('authorization', `Bearer ${token}`);
    return md;
  }

  unary(service, method, request, token) {
    return new Promise((resolve, reject) => {
      this[service][method](request, FurrowClient.metadata(token),
        { deadline: Date.now() + DEADLINE_MS }, (err, resp) => (err ? reject(err) : resolve(resp)));
    });
  }

  // Collects a server stream (GetHistory, GetSnapshot) into an array of messages.
  collect(method, request, token) {
    return new Promise((resolve, reject) => {
      const out = [];
      const call = this.studies[method](request, FurrowClient.metadata(token),
        { deadline: Date.now() + 4 * DEADLINE_MS });
      call.on('data', (m) => out.push(m));
      call.on('error', reject);
      call.on('end', () => resolve(out));
    });
  }

  // A live WatchStudy stream; the caller cancels it when its browser goes away.
  watch(studyId, token) {
    return this.studies.WatchStudy({ study_id: studyId, include_samples: false },
      FurrowClient.metadata(token));
  }

  async listStudies(token, filter = {}) {
    const studies = [];
    let page_token = '';
    do {
      const r = await this.unary('studies', 'ListStudies',
        { page_size: 1000, page_token, state: filter.state || 'STUDY_STATE_UNSPECIFIED',
          name_contains: filter.name_contains || '' }, token);
      studies.push(...r.studies);
      page_token = r.next_page_token;
    } while (page_token);
    return studies;
  }

  // Every run of a study, a page of 1000 at a time (a loop study may not fit one message).
  async results(studyId, token) {
    const runs = [];
    let study = null;
    let page_token = '';
    do {
      const r = await this.unary('studies', 'GetResults',
        { study_id: studyId, page_size: 1000, page_token }, token);
      study = r.study;
      runs.push(...r.runs);
      page_token = r.next_page_token;
    } while (page_token);
    return { study, runs };
  }
}

// gRPC status -> HTTP status for the JSON API, so a page can say why it shows nothing.
const HTTP_OF = {
  [grpc.status.UNAUTHENTICATED]: 401,
  [grpc.status.PERMISSION_DENIED]: 403,
  [grpc.status.NOT_FOUND]: 404,
  [grpc.status.INVALID_ARGUMENT]: 400,
  [grpc.status.RESOURCE_EXHAUSTED]: 413,
  [grpc.status.UNAVAILABLE]: 502,
  [grpc.status.DEADLINE_EXCEEDED]: 504,
};
const CODE_NAME = Object.fromEntries(Object.entries(grpc.status).map(([k, v]) => [v, k]));

function httpError(err) {
  const status = HTTP_OF[err.code] || 500;
  return { status, body: { error: err.details || err.message, code: CODE_NAME[err.code] || 'INTERNAL' } };
}

module.exports = { FurrowClient, httpError };
