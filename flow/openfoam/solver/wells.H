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

struct DarcyWell
{
    word name;
    bool rateControl = false;
    scalar value = 0;
    labelList cells;
    scalarList lambda;  // WI/mu per cell (m^3/(Pa s))
    scalar bhp = 0;     // flowing bottom-hole pressure of the last step (Pa)
    scalar rate = 0;    // total rate of the last step (m^3/s, injection positive)
};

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
        if (d.found("cells"))
        {
            w.cells = d.get<labelList>("cells");
        }
        else
        {
            const List<point> pts = d.get<List<point>>("points");
            w.cells.setSize(pts.size());
            forAll(pts, i)
            {
                w.cells[i] = mesh.findCell(pts[i]);
                if (w.cells[i] < 0)
                {
                    FatalIOErrorInFunction(d)
                        << "well " << w.name << ": point " << pts[i]
                        << " is outside the mesh" << exit(FatalIOError);
                }
            }
        }
        if (w.cells.empty())
        {
            FatalIOErrorInFunction(d)
                << "well " << w.name << ": no cells" << exit(FatalIOError);
        }
        forAll(w.cells, i)
        {
            if (w.cells[i] < 0 || w.cells[i] >= mesh.nCells())
            {
                FatalIOErrorInFunction(d)
                    << "well " << w.name << ": cell " << w.cells[i]
                    << " outside 0.." << mesh.nCells() - 1 << exit(FatalIOError);
            }
        }
        scalarList wi(w.cells.size());
        if (d.found("WI"))
        {
            wi = d.get<scalarList>("WI");
            if (wi.size() != w.cells.size())
            {
                FatalIOErrorInFunction(d)
                    << "well " << w.name << ": " << wi.size() << " WI values for "
                    << w.cells.size() << " cells" << exit(FatalIOError);
            }
        }
        else
        {
            const scalar rw = d.get<scalar>("rw");
            const scalar skin = d.lookupOrDefault<scalar>("skin", 0);
            forAll(w.cells, i)
            {
                const label c = w.cells[i];
                const boundBox bb(mesh.cells()[c].points(mesh.faces(), mesh.points()));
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
