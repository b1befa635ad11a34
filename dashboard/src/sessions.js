'use strict';
// Who the visitor is, as far as the dashboard cares: the token it calls furrow-server with.
// Login form -> a random session id in an HttpOnly cookie; the token itself stays in this
// process's memory and never reaches the page's scripts. With --token-file every visitor uses
// that file's token (a loopback dashboard in front of an open or single-user server).
const crypto = require('node:crypto');

const COOKIE = 'furrow_session';
const LIFETIME_MS = 12 * 3600 * 1000;

class Sessions {
  constructor({ fixedToken = null, secureCookie = false } = {}) {
    this.fixedToken = fixedToken;
    this.secureCookie = secureCookie;
    this.byId = new Map();
  }

  get loginNeeded() { return this.fixedToken === null; }

  // The token for this request, or null when the visitor has to log in.
  tokenOf(req) {
    if (!this.loginNeeded) return this.fixedToken;
    const sid = cookieValue(req.headers.cookie, COOKIE);
    const s = sid && this.byId.get(sid);
    if (!s) return null;
    if (Date.now() - s.created > LIFETIME_MS) { this.byId.delete(sid); return null; }
    return s.token;
  }

  // Starts a session for a token the server accepted; returns the Set-Cookie header value.
  start(token) {
    const sid = crypto.randomBytes(32).toString('base64url');
    this.byId.set(sid, { token, created: Date.now() });
    return this.cookie(sid, LIFETIME_MS / 1000);
  }

  end(req) {
    const sid = cookieValue(req.headers.cookie, COOKIE);
    if (sid) this.byId.delete(sid);
    return this.cookie('', 0);
  }

  cookie(value, maxAgeS) {
    return `${COOKIE}=${value}; Path=/; HttpOnly; SameSite=Strict; Max-Age=${maxAgeS}` +
      (this.secureCookie ? '; Secure' : '');
  }
}

function cookieValue(header, name) {
  for (const part of (header || '').split(';')) {
    const [k, ...v] = part.trim().split('=');
    if (k === name) return v.join('=');
  }
  return null;
}

module.exports = { Sessions };
