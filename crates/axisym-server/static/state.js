// The page's shared state: what the server last answered, what is asked,
// and what a test (or a curious user) can read (window.explorerStats).
export const $ = (id) => document.getElementById(id);

// What a test (or a curious user) can read: frames drawn, poses applied,
// requests sent, the last request's round trip.
export const stats = { frames: 0, ticks: 0, poses: 0, requests: 0, lastRoundTripMs: 0, drags: 0, renderMs: 0 };
window.explorerStats = stats;

export const state = {
  info: null,        // /api/robot/spec
  good: null,        // the last pose with status ok
  tcp: [0, 0, 0],    // the TCP asked for last
  inflight: 0,       // pose requests out
  sent: 0,           // pose requests sent
  applied: 0,        // the newest answer applied
  pending: null,
  showAll: false,
  map: null,
  sweepKey: '',
  sweep: null,
  sweepInflight: false,
  allInflight: false,
  dirty: true,
  plotsAt: 0,
  textAt: 0,
  textPending: null,
  tcpInputsPending: false,
  program: null,         // /api/program's last answer (the samples and the lines)
  programEdited: false,  // the program's text is the user's, not the default
};

