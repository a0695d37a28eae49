#!/usr/bin/python3
"""The deployment files, run for real where this machine can: `make install` into a staging
tree; partusd from that tree on deploy/partusd.example.json (paths and tokens swapped for
temporary ones) with its roles; systemd-analyze verify and the offline security rating of
deploy/partusd.service; nginx -t on deploy/nginx/partus.conf and then nginx terminating TLS in
front of partusd, with partusctl and the Python example over wss:// verifying a throw-away
certificate; every shared library the programs link comes from a package the Containerfile's
runtime stage installs."""
import json
import os
import re
import secrets
import shutil
import signal
import socket
import ssl
import subprocess
import sys
import tempfile
import time
import urllib.request

ROOT = os.environ.get("PARTUS_ROOT", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
BUILD = os.environ.get("PARTUS_BUILD", os.path.join(ROOT, "build"))
TMP = tempfile.mkdtemp(prefix="partus-deploy-")
STAGE = os.path.join(TMP, "stage")
PREFIX = os.path.join(STAGE, "opt", "partus")
TOKENS = {role: secrets.token_hex(24) for role in ("viewer", "instructor", "script", "bridge")}
failures = 0
procs = []


def report(name, ok, detail=""):
    global failures
    failures += not ok
    print(f"{'PASS' if ok else 'FAIL'} ctl_deploy/{name}{'' if ok else ': ' + detail}", flush=True)


def run(*cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, timeout=300, **kw)


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def ctl(port, *args, scheme="ws", role="script"):
    r = run(os.path.join(PREFIX, "bin", "partusctl"), "--url", f"{scheme}://127.0.0.1:{port}/",
            "--token", TOKENS[role], "--timeout", "10", *args)
    return r.returncode, r.stdout, r.stderr


def install_tree():
    build = os.path.relpath(BUILD, ROOT)
    r = run("make", "--no-print-directory", "-C", ROOT, f"BUILD={build}", "install", f"DESTDIR={STAGE}")
    assert r.returncode == 0, r.stderr[-2000:]
    for f in ("bin/partusd", "bin/partusctl", "bin/partus", "assets/scenarios/neck-bench.json",
              "assets/data/neck-presets.json", "deploy/partusd.service", "deploy/partusd.example.json",
              "deploy/nginx/partus.conf", "deploy/README.md"):
        assert os.path.isfile(os.path.join(PREFIX, f)), f"make install left out {f}"
    assert os.access(os.path.join(PREFIX, "bin", "partusctl"), os.X_OK)


def staged_config():
    """deploy/partusd.example.json with the staging tree, a temporary state and real tokens."""
    cfg = json.load(open(os.path.join(ROOT, "deploy", "partusd.example.json")))
    text = json.dumps(cfg).replace("/opt/partus", PREFIX).replace("/var/lib/partus", os.path.join(TMP, "var"))
    cfg = json.loads(text)
    assert cfg["bind"] == "127.0.0.1" and cfg["anonymous_role"] is None
    assert sorted(t["role"] for t in cfg["tokens"]) == sorted(TOKENS)
    for t in cfg["tokens"]:
        assert t["token"].startswith("REPLACE-"), "the sample must not carry a usable token"
        t["token"] = TOKENS[t["role"]]
    cfg["port"] = 0
    path = os.path.join(TMP, "partusd.json")
    json.dump(cfg, open(path, "w"))
    return path


def start_partusd(config):
    p = subprocess.Popen([os.path.join(PREFIX, "bin", "partusd"), "--config", config], stdout=subprocess.PIPE,
                         stderr=open(os.path.join(TMP, "partusd.log"), "w"), text=True, cwd=TMP)
    procs.append(p)
    line = p.stdout.readline()
    m = re.search(r":(\d+)/", line)
    assert m, f"partusd did not start: {line!r} {open(os.path.join(TMP, 'partusd.log')).read()[-1000:]}"
    return int(m.group(1))


def example_config_runs():
    port = start_partusd(staged_config())
    rc, out, err = ctl(port, "load", "neck-bench")
    assert rc == 0 and "session: 1" in out, (rc, out, err)
    rc, out, err = ctl(port, "step", "10")
    assert rc == 0 and "steps: 10" in out, (rc, out, err)
    rc, _, err = ctl(port, "step", "1", role="viewer")
    assert rc == 4 and "(forbidden)" in err, (rc, err)
    rc, out, _ = ctl(port, "get", "state", role="viewer")
    assert rc == 0 and "0.01 s" in out, out
    r = run(os.path.join(PREFIX, "bin", "partusctl"), "--url", f"ws://127.0.0.1:{port}/", "ping")
    assert r.returncode == 4 and "(unauthorized)" in r.stderr, "anonymous access is on"
    return port


def systemd_unit():
    if not shutil.which("systemd-analyze"):
        raise AssertionError("systemd-analyze is missing (Debian package systemd)")
    unit_dir = os.path.join(TMP, "units")
    os.makedirs(unit_dir)
    text = open(os.path.join(ROOT, "deploy", "partusd.service")).read().replace("/opt/partus", PREFIX)
    unit = os.path.join(unit_dir, "partusd.service")
    open(unit, "w").write(text)
    r = run("systemd-analyze", "verify", unit)
    problems = [line for line in (r.stdout + r.stderr).splitlines() if "partusd.service" in line]
    assert r.returncode == 0 and not problems, r.stdout + r.stderr
    r = run("systemd-analyze", "security", "--offline=yes", "--no-pager", unit)
    m = re.search(r"Overall exposure level for partusd.service: ([\d.]+) (\w+)", r.stdout)
    assert m, r.stdout[-1000:] + r.stderr[-1000:]
    print(f"# systemd-analyze security: exposure {m.group(1)} {m.group(2)} (0 = fully confined, 10 = exposed)")
    assert float(m.group(1)) <= 2.0, f"exposure {m.group(1)}: {r.stdout}"


def nginx_config(partusd_port):
    if not shutil.which("nginx"):
        raise AssertionError("nginx is missing (deploy/install-deps.sh installs nginx-light)")
    conf_dir = os.path.join(TMP, "nginx")
    os.makedirs(os.path.join(conf_dir, "logs"))
    os.chmod(TMP, 0o755)  # the worker, run as nobody, reads nothing here but needs to pass through
    key, cert = os.path.join(conf_dir, "privkey.pem"), os.path.join(conf_dir, "fullchain.pem")
    r = run("openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-days", "1", "-subj", "/CN=127.0.0.1",
            "-addext", "subjectAltName=IP:127.0.0.1", "-keyout", key, "-out", cert)
    assert r.returncode == 0, r.stderr
    http_port, https_port = free_port(), free_port()
    site = open(os.path.join(ROOT, "deploy", "nginx", "partus.conf")).read()
    site = re.sub(r"^\s*listen \[::\].*\n", "", site, flags=re.M)  # loopback IPv4 only here
    site = (site.replace("listen 80;", f"listen 127.0.0.1:{http_port};")
                .replace("listen 443 ", f"listen 127.0.0.1:{https_port} ")
                .replace("127.0.0.1:8080", f"127.0.0.1:{partusd_port}")
                .replace("/etc/ssl/partus/", conf_dir + "/")
                .replace("/var/log/nginx/", conf_dir + "/logs/"))
    assert site.count(conf_dir) == 3, "certificate or log paths moved in partus.conf"
    open(os.path.join(conf_dir, "partus.conf"), "w").write(site)
    main = os.path.join(conf_dir, "nginx.conf")
    open(main, "w").write(f"""daemon off;
pid {conf_dir}/nginx.pid;
error_log {conf_dir}/logs/error.log warn;
events {{}}
http {{
    client_body_temp_path {conf_dir}/body; proxy_temp_path {conf_dir}/proxy;
    fastcgi_temp_path {conf_dir}/fcgi; uwsgi_temp_path {conf_dir}/uwsgi; scgi_temp_path {conf_dir}/scgi;
    include {conf_dir}/partus.conf;
}}
""")
    r = run("nginx", "-t", "-p", conf_dir, "-c", main)
    assert r.returncode == 0 and "test is successful" in r.stderr, r.stderr
    return main, conf_dir, cert, http_port, https_port


def nginx_tls_proxy(main, conf_dir, cert, http_port, https_port):
    p = subprocess.Popen(["nginx", "-p", conf_dir, "-c", main], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    procs.append(p)
    ctx = ssl.create_default_context(cafile=cert)
    end = time.monotonic() + 15
    while True:
        try:
            with urllib.request.urlopen(f"https://127.0.0.1:{https_port}/healthz", context=ctx, timeout=5) as r:
                assert r.status == 200 and r.read().decode().strip() == "ok"
            break
        except OSError:
            if time.monotonic() > end or p.poll() is not None:
                raise
            time.sleep(0.1)
    # the WebSocket through the proxy, TLS verified against the throw-away certificate
    rc, out, err = ctl(https_port, "--ca", cert, "get", "state", scheme="wss")
    assert rc == 0 and "neck-bench.json" in out, (rc, out, err)
    r = subprocess.run([os.path.join(PREFIX, "bin", "partusctl"), "--url", f"wss://127.0.0.1:{https_port}/",
                        "--ca", cert, "--token", TOKENS["script"], "--jsonl"],
                       input='resume\npause\nstep 5\n{"op":"get_state"}\nresume\n', capture_output=True, text=True,
                       timeout=60)
    replies = [json.loads(line) for line in r.stdout.splitlines()]
    assert r.returncode == 0 and [x["ok"] for x in replies] == [True] * 5, r.stdout + r.stderr
    rc, out, err = ctl(https_port, "--ca", cert, "--json", "watch", "frames", "--count", "2", "--for", "20", scheme="wss",
                       role="viewer")
    assert rc == 0 and len(out.splitlines()) == 2 and "poses" in out, (rc, out, err)
    # the Python example through the proxy, trusting the certificate by the standard variable
    r = run(os.path.join(ROOT, "examples", "neck_stiffness.py"), "--url", f"wss://127.0.0.1:{https_port}/",
            "--token", TOKENS["instructor"], "--json", env=dict(os.environ, SSL_CERT_FILE=cert))
    rows = [json.loads(line) for line in r.stdout.splitlines()]
    assert r.returncode == 0 and len(rows) == 4 and all(x["steady"] for x in rows), r.stdout + r.stderr
    # an unverifiable certificate is refused; --insecure is the explicit way round
    rc, _, err = ctl(https_port, "ping", scheme="wss")
    assert rc == 3 and "cannot connect" in err, (rc, err)
    rc, out, _ = ctl(https_port, "--insecure", "ping", scheme="wss")
    assert rc == 0 and "uptime_s" in out
    # plain HTTP is sent to HTTPS; the token in a query never reaches the access log
    conn = socket.create_connection(("127.0.0.1", http_port), timeout=5)
    conn.sendall(b"GET /healthz HTTP/1.0\r\nHost: partus.example.org\r\n\r\n")
    head = conn.recv(4096).decode()
    conn.close()
    assert head.startswith("HTTP/1.1 301") and "Location: https://partus.example.org/healthz" in head, head
    urllib.request.urlopen(f"https://127.0.0.1:{https_port}/healthz?token={TOKENS['viewer']}", context=ctx).read()
    log = open(os.path.join(conf_dir, "logs", "partus.access.log")).read()
    assert "/healthz" in log and TOKENS["viewer"] not in log, log[-500:]
    # partusctl's upgrade asks for the path of its URL, "/", and nginx switched protocols
    assert '"GET / HTTP/1.1" 101' in log, log[-500:]


def container_libraries():
    text = open(os.path.join(ROOT, "deploy", "Containerfile")).read()
    runtime = text[text.rindex("FROM "):]
    m = re.search(r"apt-get install -y --no-install-recommends \\\n(.*?)\n \&\&", runtime, re.S)
    assert m, "no apt-get install in the Containerfile's runtime stage"
    listed = m.group(1).replace("\\", " ").split()
    # what apt installs for them: the packages and everything they depend on, from dpkg's records
    installed, pending = set(), list(listed)
    while pending:
        pkg = pending.pop()
        if pkg in installed:
            continue
        installed.add(pkg)
        deps = run("dpkg-query", "-W", "-f=${Pre-Depends}, ${Depends}", pkg).stdout
        pending += [alt.split()[0].split(":")[0] for alt in re.split(r"[,|]", deps) if alt.strip()]
    needed = {}
    for prog in ("partusd", "partusctl", "partus"):
        for line in run("ldd", os.path.join(PREFIX, "bin", prog)).stdout.splitlines():
            parts = line.split("=>")
            if len(parts) == 2 and parts[1].strip().startswith("/"):
                lib = parts[1].split()[0]
                owner = run("dpkg", "-S", lib)
                if owner.returncode != 0:
                    owner = run("dpkg", "-S", os.path.realpath(lib))
                assert owner.returncode == 0, f"no Debian package owns {lib}"
                needed[owner.stdout.split(":")[0]] = lib
    missing = {pkg: lib for pkg, lib in needed.items() if pkg not in installed}
    assert not missing, f"the runtime stage lacks {missing}"
    # and the runtime stage runs what the build stage installed
    assert "make install DESTDIR=/stage PREFIX=/opt/partus" in text and "COPY --from=build /stage/opt/partus" in text


def main():
    cases = [("install_tree", install_tree, ()), ("example_config_runs", example_config_runs, ())]
    port = None
    for name, fn, args in cases:
        try:
            port = fn(*args) or port
            report(name, True)
        except Exception as e:
            report(name, False, f"{type(e).__name__}: {e}")
            return
    for name, fn in (("systemd_unit", systemd_unit), ("container_libraries", container_libraries)):
        try:
            fn()
            report(name, True)
        except Exception as e:
            report(name, False, f"{type(e).__name__}: {e}")
    try:
        nginx = nginx_config(port)
        report("nginx_config", True)
    except Exception as e:
        report("nginx_config", False, f"{type(e).__name__}: {e}")
        return
    try:
        nginx_tls_proxy(*nginx)
        report("nginx_tls_proxy", True)
    except Exception as e:
        report("nginx_tls_proxy", False, f"{type(e).__name__}: {e}")


if __name__ == "__main__":
    try:
        main()
    finally:
        for p in reversed(procs):
            p.send_signal(signal.SIGTERM if p.args[0] != "nginx" else signal.SIGQUIT)
            try:
                p.wait(20)
            except subprocess.TimeoutExpired:
                p.kill()
        shutil.rmtree(TMP, ignore_errors=True)
    sys.exit(1 if failures else 0)
