import pytest
def _sigign():
    for line in open("/proc/self/status"):
        if line.startswith("SigIgn"):
            return int(line.split()[1], 16) & 2
@pytest.fixture(autouse=True)
def _report(request):
    with open("/tmp/sigign.txt", "a") as f:
        f.write(f"{request.node.nodeid}: SIGINT ignored={bool(_sigign())}\n")
    yield
