// Wells of fracpipeDarcyFoam, read from constant/wells:
//
//   wells
//   {
//       INJ  { mode rate; value -1e-4; cells (210); WI (3.1e-13); }
//       PROD { mode bhp;  value 1.5e7; points ((95 95 5)); rw 0.1; skin 0; }
//   }
//
// mode rate: value is the total volumetric rate (m^3/s at reservoir conditions),
//            positive for injection into the reservoir, negative for production
//            (the sign convention of fracpipe's built-in solver).
// mode bhp:  value is the flowing bottom-hole pressure (Pa).
// cells (labels) or points (coordinates, each located with findCell) give the
// completed cells. WI is the Peaceman index per cell (m^3; the cell flow is
// WI/mu (p_well - p_cell) into the cell); when absent it is computed for a vertical well in z:
// WI = 2 pi sqrt(kx ky) dz / (ln(r0/rw) + skin),
// r0 = 0.28 sqrt(sqrt(ky/kx) dx^2 + sqrt(kx/ky) dy^2)/((ky/kx)^1/4 + (kx/ky)^1/4).
//
// In parallel (-parallel on a decomposePar'd case) every completion belongs to exactly
// one processor, which keeps it in its local cells/lambda; the others hold nothing of it.
// cells are labels of the undecomposed mesh, mapped to the local cells through
// constant/polyMesh/cellProcAddressing (written by decomposePar). A point is located with
// findCell on every processor; when more than one finds it (a point on a processor
// boundary) the lowest-numbered one keeps it, so the completion still counts once.
// nCells is the global number of completions, the same on every processor.
struct DarcyWell
{
    word name;
    bool rateControl = false;
    scalar value = 0;
    labelList cells;    // completed cells of this processor (local labels)
    scalarList lambda;  // WI/mu per local cell (m^3/(Pa s))
    label nCells = 0;   // completions over all processors
    scalar bhp = 0;     // flowing bottom-hole pressure of the last step (Pa)
    scalar rate = 0;    // total rate of the last step (m^3/s, injection positive)
};

// Local-to-global cell labels of this processor's mesh (decomposePar's
// constant/polyMesh/cellProcAddressing), read once.
const labelIOList& cellProcAddressing(const fvMesh& mesh)
{
    static autoPtr<labelIOList> addr;
    if (!addr.valid())
    {
        IOobject io
        (
            "cellProcAddressing", mesh.facesInstance(), polyMesh::meshSubDir, mesh,
            IOobject::MUST_READ, IOobject::NO_WRITE, false
        );
        if (!io.typeHeaderOk<labelIOList>(true))
        {
            FatalErrorInFunction
                << "wells given by cells (labels of the undecomposed mesh) need "
                << io.objectPath() << " (written by decomposePar) in a parallel run;"
                << " give the wells by points instead" << exit(FatalError);
        }
        addr.reset(new labelIOList(io));
    }
    return addr();
}

List<DarcyWell> readWells(const fvMesh& mesh, const volVectorField& K, scalar mu)
{
    IOdictionary dict
    (
        IOobject
        (
            "wells", mesh.time().constant(), mesh,
            IOobject::MUST_READ, IOobject::NO_WRITE
        )
    );
    const dictionary& wd = dict.subDict("wells");
    DynamicList<DarcyWell> wells;
    for (const entry& e : wd)
    {
        if (!e.isDict())
        {
            continue;
        }
        const dictionary& d = e.dict();
        DarcyWell w;
        w.name = e.keyword();
        const word mode = d.get<word>("mode");
        if (mode != "rate" && mode != "bhp")
        {
            FatalIOErrorInFunction(d)
                << "well " << w.name << ": mode " << mode
                << ": expected rate or bhp" << exit(FatalIOError);
        }
        w.rateControl = (mode == "rate");
        w.value = d.get<scalar>("value");
        // Completion k of the dictionary's list is local cell w.cells[i] with
        // global[i] = k on the one processor that has it.
        DynamicList<label> local;
        DynamicList<label> global;
        label n = 0;
        if (d.found("cells"))
        {
            const labelList cells = d.get<labelList>("cells");
            n = cells.size();
            const label nTotal = returnReduce(mesh.nCells(), sumOp<label>());
            forAll(cells, k)
            {
                if (cells[k] < 0 || cells[k] >= nTotal)
                {
                    FatalIOErrorInFunction(d)
                        << "well " << w.name << ": cell " << cells[k]
                        << " outside 0.." << nTotal - 1 << exit(FatalIOError);
                }
            }
            if (!Pstream::parRun())
            {
                local = cells;
                global = identity(n);
            }
            else
            {
                const labelIOList& addr = cellProcAddressing(mesh);
                Map<label> toLocal(2*addr.size());
                forAll(addr, c)
                {
                    toLocal.insert(addr[c], c);
                }
                forAll(cells, k)
                {
                    if (toLocal.found(cells[k]))
                    {
                        local.append(toLocal[cells[k]]);
                        global.append(k);
                    }
                }
            }
        }
        else
        {
            const List<point> pts = d.get<List<point>>("points");
            n = pts.size();
            labelList found(n, -1);
            labelList owner(n, Pstream::nProcs());
            forAll(pts, k)
            {
                found[k] = mesh.findCell(pts[k]);
                if (found[k] >= 0)
                {
                    owner[k] = Pstream::myProcNo();
                }
            }
            Pstream::listCombineGather(owner, minEqOp<label>());
            Pstream::listCombineScatter(owner);
            forAll(pts, k)
            {
                if (owner[k] == Pstream::nProcs())
                {
                    FatalIOErrorInFunction(d)
                        << "well " << w.name << ": point " << pts[k]
                        << " is outside the mesh" << exit(FatalIOError);
                }
                if (owner[k] == Pstream::myProcNo())
                {
                    local.append(found[k]);
                    global.append(k);
                }
            }
        }
        if (n == 0)
        {
            FatalIOErrorInFunction(d)
                << "well " << w.name << ": no cells" << exit(FatalIOError);
        }
        // Every completion found exactly once over all processors.
        {
            labelList count(n, 0);
            forAll(global, i)
            {
                ++count[global[i]];
            }
            Pstream::listCombineGather(count, plusEqOp<label>());
            Pstream::listCombineScatter(count);
            forAll(count, k)
            {
                if (count[k] != 1)
                {
                    FatalIOErrorInFunction(d)
                        << "well " << w.name << ": completion " << k << " found on "
                        << count[k] << " processors (expected 1)"
                        << exit(FatalIOError);
                }
            }
        }
        w.cells.transfer(local);
        w.nCells = n;
        scalarList wi(w.cells.size());
        if (d.found("WI"))
        {
            const scalarList all = d.get<scalarList>("WI");
            if (all.size() != n)
            {
                FatalIOErrorInFunction(d)
                    << "well " << w.name << ": " << all.size() << " WI values for "
                    << n << " cells" << exit(FatalIOError);
            }
            forAll(all, k)
            {
                if (!(all[k] > 0))
                {
                    FatalIOErrorInFunction(d)
                        << "well " << w.name << ": WI " << all[k] << " must be positive"
                        << exit(FatalIOError);
                }
            }
            forAll(global, i)
            {
                wi[i] = all[global[i]];
            }
        }
        else
        {
            const scalar rw = d.get<scalar>("rw");
            const scalar skin = d.lookupOrDefault<scalar>("skin", 0);
            forAll(w.cells, i)
            {
                const label c = w.cells[i];
                // (doReduce false: only this processor has the cell; boundBox's default
                // reduces over all processors and would wait for the others)
                const boundBox bb
                (
                    mesh.cells()[c].points(mesh.faces(), mesh.points()), false
                );
                const vector span = bb.span();
                const vector& k = K[c];
                const scalar ax = Foam::sqrt(Foam::sqrt(k.y()/k.x()));
                const scalar ay = 1/ax;
                const scalar r0 =
                    0.28*Foam::sqrt
                    (
                        Foam::sqrt(k.y()/k.x())*sqr(span.x())
                      + Foam::sqrt(k.x()/k.y())*sqr(span.y())
                    )/(ax + ay);
                wi[i] = constant::mathematical::twoPi*Foam::sqrt(k.x()*k.y())*span.z()
                    /(Foam::log(r0/rw) + skin);
            }
        }
        w.lambda.setSize(wi.size());
        forAll(wi, i)
        {
            if (!(wi[i] > 0))
            {
                FatalIOErrorInFunction(d)
                    << "well " << w.name << ": WI " << wi[i] << " must be positive"
                    << exit(FatalIOError);
            }
            w.lambda[i] = wi[i]/mu;
        }
        wells.append(w);
    }
    return List<DarcyWell>(std::move(wells));
}

// Solves the small dense system a x = b (Gaussian elimination, partial pivoting).
scalarList solveDense(List<scalarList> a, scalarList b)
{
    const label n = b.size();
    for (label c = 0; c < n; ++c)
    {
        label piv = c;
        for (label r = c + 1; r < n; ++r)
        {
            if (mag(a[r][c]) > mag(a[piv][c]))
            {
                piv = r;
            }
        }
        Swap(a[c], a[piv]);
        Swap(b[c], b[piv]);
        for (label r = c + 1; r < n; ++r)
        {
            const scalar f = a[r][c]/a[c][c];
            for (label j = c; j < n; ++j)
            {
                a[r][j] -= f*a[c][j];
            }
            b[r] -= f*b[c];
        }
    }
    scalarList x(n);
    for (label r = n - 1; r >= 0; --r)
    {
        scalar s = b[r];
        for (label j = r + 1; j < n; ++j)
        {
            s -= a[r][j]*x[j];
        }
        x[r] = s/a[r][r];
    }
    return x;
}
