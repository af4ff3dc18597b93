"""Example 1: a closed tour through four regions (the README's example)."""
from racingline.geometry import Disk, Ellipse
from racingline.tspn import solve

regions = [
    Ellipse(center=(0, 0), a=2, b=1),
    Ellipse(center=(10, 1), a=1, b=3, angle=0.5),  # rotated by 0.5 rad
    Disk(center=(6, 8), radius=1.5),
    Disk(center=(-3, 6), radius=1),
]
result = solve(regions, algorithm="cih+c3opt", seed=0)
print(f"length {result.length:.4f} in {result.seconds * 1e3:.2f} ms ({result.status})")
for i, p in zip(result.order, result.points):
    print(f"region {i}: entry point ({p[0]:.3f}, {p[1]:.3f})")
assert result.verify(regions) is None  # the independent feasibility check
