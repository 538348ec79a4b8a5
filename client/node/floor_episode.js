#!/usr/bin/env node
// Floor Positioning episodes planned by a vts-server, from Node.js. The proto is loaded at run time
// (@grpc/proto-loader), so nothing is generated; the world (true state, walls, sensor, rewards) is
// the C++ simulator run as a child process (vts-world), standing in for a robot.
//
//   node floor_episode.js --server 127.0.0.1:50051 --world ../../build/bin/vts-world --episodes 2
'use strict';
const fs = require('fs');
const path = require('path');
const readline = require('readline');
const { spawn } = require('child_process');
const grpc = require('@grpc/grpc-js');
const protoLoader = require('@grpc/proto-loader');

const USAGE = `usage: floor_episode.js [--server host:port] [--world path/to/vts-world]
  [--model floor/oracle] [--seed 1] [--episodes 1] [--queries 100] [--proto path/to/proto]
  [--token T] [--tls_ca_file ca.pem] [--require_goal]`;

function parseArgs(argv) {
  const args = {
    server: '127.0.0.1:50051', world: 'vts-world', model: 'floor/oracle', seed: 1, episodes: 1,
    queries: 100, proto: path.join(__dirname, '..', '..', 'proto'), token: '', tls_ca_file: '',
    require_goal: false,
  };
  for (let i = 0; i < argv.length; ++i) {
    const name = argv[i].replace(/^--/, '');
    if (name === 'help') { console.log(USAGE); process.exit(0); }
    if (!(name in args)) { console.error(`unknown flag ${argv[i]}\n${USAGE}`); process.exit(2); }
    if (typeof args[name] === 'boolean') { args[name] = true; continue; }
    if (i + 1 >= argv.length) { console.error(`${argv[i]} needs a value`); process.exit(2); }
    args[name] = typeof args[name] === 'number' ? Number(argv[++i]) : argv[++i];
  }
  return args;
}

// The C++ world behind vts-world's line protocol: one command, one JSON reply.
class World {
  constructor(binary) {
    this.proc = spawn(binary, ['--domain', 'floor'], { stdio: ['pipe', 'pipe', 'inherit'] });
    this.replies = readline.createInterface({ input: this.proc.stdout })[Symbol.asyncIterator]();
  }
  async ask(line) {
    this.proc.stdin.write(line + '\n');
    const { value, done } = await this.replies.next();
    if (done) throw new Error(`vts-world exited on '${line}'`);
    const reply = JSON.parse(value);
    if (reply.error) throw new Error(`vts-world: ${reply.error}`);
    return reply;
  }
  reset(seed) { return this.ask(`reset ${seed}`); }
  step(action) { return this.ask(`step ${action}`); }
  close() { this.proc.stdin.end(); }
}

function plannerStub(args) {
  const definition = protoLoader.loadSync('vts/v1/planner.proto', {
    includeDirs: [args.proto], keepCase: true, longs: Number, enums: String, defaults: true, oneofs: true,
  });
  const { PlannerService } = grpc.loadPackageDefinition(definition).vts.v1;
  const credentials = args.tls_ca_file
    ? grpc.credentials.createSsl(fs.readFileSync(args.tls_ca_file))
    : grpc.credentials.createInsecure();
  return new PlannerService(args.server, credentials);
}

// One unary call with a 10 s deadline and the bearer token, as a promise.
function call(stub, args, method, request) {
  const metadata = new grpc.Metadata();
  if (args.token) metadata.set('authorization', `Bearer ${args.token}`);
  return new Promise((resolve, reject) => {
    stub[method](request, metadata, { deadline: Date.now() + 10000 }, (error, response) => {
      if (error) reject(new Error(`${method}: ${grpc.status[error.code]}: ${error.details}`));
      else resolve(response);
    });
  });
}

async function runEpisode(stub, args, world, seed) {
  const session = await call(stub, args, 'Reset', {
    model: args.model, seed, settings: { queries: args.queries },
  });
  let reply = await world.reset(seed);
  let total = 0;
  let executed = null;
  try {
    for (;;) {
      // The observation is Floor's four wall distances: left, down, right, up.
      const request = {
        session_id: session.session_id, observation: { vector: { values: reply.observation.vector } },
      };
      if (executed !== null) request.executed_action = executed;
      const response = await call(stub, args, 'ObserveAndPlan', request);
      executed = response.plan.action;
      reply = await world.step(executed);
      total += reply.reward;
      if (reply.done) break;
    }
  } finally {
    await call(stub, args, 'CloseSession', { session_id: session.session_id });
  }
  return { reply, total };
}

async function main() {
  const args = parseArgs(process.argv.slice(2));
  const stub = plannerStub(args);
  const models = await call(stub, args, 'ListModels', {});
  console.log('models:', models.models.map((m) => m.name).join(', '));
  const world = new World(args.world);
  let failures = 0;
  try {
    for (let e = 0; e < args.episodes; ++e) {
      const { reply, total } = await runEpisode(stub, args, world, args.seed + e);
      const [x, y] = reply.state;
      const end = reply.reached_goal ? 'reached the goal' : 'did not reach the goal';
      console.log(`episode ${e}: ${end} in ${reply.step} steps, reward ${total}, ` +
                  `final position (${x.toFixed(2)}, ${y.toFixed(2)})`);
      if (!reply.reached_goal) failures += 1;
    }
  } finally {
    world.close();
    stub.close();
  }
  return args.require_goal && failures > 0 ? 1 : 0;
}

main().then((code) => process.exit(code), (error) => {
  console.error(`floor_episode.js: ${error.message}`);
  process.exit(1);
});
