# fake_registry.py - a fake registry server for tests/cli/t_mirror.sh:
# answers GET with the bytes of the file in DIR named by the request's
# path and query, percent-encoded whole (as jq's @uri encodes them), 404
# for anything else.  Listens on 127.0.0.1 only, on a free port it
# prints as "listening on http://127.0.0.1:PORT/", and exits after at
# most SECONDS.  Usage: python3 fake_registry.py DIR SECONDS
import http.server
import os
import sys
import threading
import urllib.parse

root = sys.argv[1]
life = float(sys.argv[2])


class Handler(http.server.BaseHTTPRequestHandler):
    def do_GET(self):
        name = urllib.parse.quote(self.path, safe="")
        path = os.path.join(root, name)
        if not os.path.isfile(path):
            self.send_response(404)
            self.send_header("Content-Length", "0")
            self.end_headers()
            return
        with open(path, "rb") as f:
            body = f.read()
        self.send_response(200)
        self.send_header("Content-Type", "application/octet-stream")
        self.send_header("Content-Length", str(len(body)))
        self.end_headers()
        self.wfile.write(body)

    def log_message(self, fmt, *args):
        pass


srv = http.server.ThreadingHTTPServer(("127.0.0.1", 0), Handler)
threading.Timer(life, srv.shutdown).start()
print("listening on http://127.0.0.1:%d/" % srv.server_address[1],
      flush=True)
srv.serve_forever()
